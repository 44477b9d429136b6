// Explicit snapshots (Database::GetSnapshot): a handle keeps reading its
// generation across commits, refreshes and compactions; holders outlive the
// Database; reader threads use refs and views while another thread refreshes.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "mocapdb/database.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

std::span<const std::byte> BytesOf(const std::string& text) {
  return {reinterpret_cast<const std::byte*>(text.data()), text.size()};
}

std::string TextOf(std::span<const std::byte> bytes) {
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

// The rotations of a stored motion, read with a verified Get.
std::vector<Quat> AllRotations(const Database& db, const MotionRef& ref) {
  std::vector<Quat> rotations(size_t{ref.frame_count()} * ref.joint_count());
  GetRequest request;
  request.frames = FrameRange{0, ref.frame_count()};
  Status status = db.Get(ref, request, PoseBuffer{rotations, {}, {}});
  EXPECT_TRUE(status.ok()) << status.ToString();
  return rotations;
}

bool SameRotations(const std::vector<Quat>& rotations, const Motion& motion) {
  return rotations.size() == motion.rotations.size() &&
         std::memcmp(rotations.data(), motion.rotations.data(), rotations.size() * sizeof(Quat)) ==
             0;
}

TEST(Snapshots, HandleReadsItsGenerationAcrossCommitRefreshAndCompaction) {
  TempDir dir;
  const std::filesystem::path path = dir / "db.mocap";
  const Motion first = RandomMotion(1, RandomMotionOptions{5, 5, 120, 120, 0.2});
  const Motion second = RandomMotion(2, RandomMotionOptions{7, 7, 90, 90, 0.2});
  auto writer = OpenWriter(path);
  ASSERT_TRUE(writer->Put("walk", first, MakeLayout("frame:16")).ok());
  ASSERT_TRUE(writer->PutSection("notes", BytesOf("first")).ok());
  ASSERT_TRUE(writer->Commit().ok());

  auto reader = OpenReader(path);
  std::optional<DatabaseSnapshot> held = reader->GetSnapshot();
  ASSERT_TRUE(held->valid());
  const uint64_t generation = held->generation();
  EXPECT_EQ(generation, reader->Stats().generation);

  ASSERT_TRUE(writer->Put("walk", second, MakeLayout("joint"), /*replace=*/true).ok());
  ASSERT_TRUE(writer->Put("run", second, MakeLayout("full")).ok());
  ASSERT_TRUE(writer->PutSection("notes", BytesOf("second")).ok());
  ASSERT_TRUE(writer->Commit().ok());
  ASSERT_TRUE(writer->Compact().ok());
  writer.reset();  // its mapping would count below
  ASSERT_TRUE(reader->Refresh().ok());
  EXPECT_GT(reader->Stats().generation, generation);

  // The current state has the second version; the handle, the first.
  auto now = reader->Find("walk");
  ASSERT_TRUE(now.ok());
  EXPECT_TRUE(SameRotations(AllRotations(*reader, *now), second));
  auto then = reader->Find("walk", *held);
  ASSERT_TRUE(then.ok()) << then.status().ToString();
  EXPECT_TRUE(SameRotations(AllRotations(*reader, *then), first));
  EXPECT_FALSE(then->SameEntry(*now));
  EXPECT_TRUE(reader->Find("run", *held).status().IsNotFound());
  EXPECT_TRUE(reader->Find("run").ok());
  auto old_notes = reader->Section("notes", *held);
  ASSERT_TRUE(old_notes.ok());
  EXPECT_EQ(TextOf(*old_notes), "first");
  EXPECT_EQ(TextOf(*reader->Section("notes")), "second");
  std::vector<std::string> keys;
  ASSERT_TRUE(
      reader->ForEachMotion([&](const MotionRef& ref) { keys.emplace_back(ref.key()); }, *held)
          .ok());
  EXPECT_EQ(keys, std::vector<std::string>{"walk"});
  EXPECT_EQ(held->generation(), generation);

  // Two files are mapped: the compacted one and the first, which the handle
  // and the ref from it hold; copies are further holds, and the first file
  // goes with the last of them.
  EXPECT_EQ(MappingsOfFile(path).count, 2u);
  then = Status::NotFound("dropped");
  std::optional<DatabaseSnapshot> copy = *held;
  held.reset();
  EXPECT_EQ(MappingsOfFile(path).count, 2u) << "the copy still holds the first state";
  { const DatabaseSnapshot moved = std::move(*copy); }
  EXPECT_EQ(MappingsOfFile(path).count, 1u);
  EXPECT_EQ(TextOf(*reader->Section("notes")), "second");
}

TEST(Snapshots, AnEmptyHandleIsRefusedByEveryCall) {
  TempDir dir;
  auto writer = OpenWriter(dir / "db.mocap");
  ASSERT_TRUE(writer->Put("walk", RandomMotion(3), MakeLayout("full")).ok());
  ASSERT_TRUE(writer->Commit().ok());
  const DatabaseSnapshot none;
  EXPECT_FALSE(none.valid());
  EXPECT_EQ(none.generation(), 0u);
  Status find = writer->Find("walk", none).status();
  EXPECT_TRUE(find.IsInvalidArgument()) << find.ToString();
  EXPECT_NE(find.message().find("db.mocap"), std::string_view::npos) << find.ToString();
  EXPECT_TRUE(writer->Section("notes", none).status().IsInvalidArgument());
  EXPECT_TRUE(writer->ForEachMotion([](const MotionRef&) {}, none).IsInvalidArgument());
}

TEST(Snapshots, RefsAndViewsOutliveTheDatabaseAndTheirMappingGoesWithTheLast) {
  TempDir dir;
  const std::filesystem::path path = dir / "db.mocap";
  const Motion motion = RandomMotion(4, RandomMotionOptions{6, 6, 200, 200, 0.0});
  {
    auto writer = OpenWriter(path);
    ASSERT_TRUE(writer->Put("walk", motion, MakeLayout("full")).ok());
    ASSERT_TRUE(writer->Commit().ok());
  }
  auto reader = OpenReader(path);
  std::optional<MotionRef> ref = *reader->Find("walk");
  std::optional<RotationView> view = *reader->Rotations(*ref, 2, {0, 200});
  reader.reset();
  ASSERT_EQ(MappingsOfFile(path).count, 1u);
  EXPECT_EQ(ref->key(), "walk");  // the key lives in the map
  for (uint32_t f = 0; f < view->size(); ++f) {
    ASSERT_TRUE(SameBits((*view)[f], motion.rotation(f, 2))) << "frame " << f;
  }
  ref.reset();
  EXPECT_EQ(MappingsOfFile(path).count, 1u) << "the view still holds the state";
  view.reset();
  EXPECT_EQ(MappingsOfFile(path).count, 0u);
}

// Reader threads take their refs through a snapshot the refreshing thread
// hands over (Find(key, snapshot), Get, views), keep the last view across
// rounds and drop old holders while the main thread refreshes onto commits
// and compactions of a writer thread. Under TSan this checks the counting;
// everywhere, that every read is one of the two versions, whole.
TEST(Concurrency, ReaderThreadsUseRefsAndViewsWhileAnotherThreadRefreshes) {
  TempDir dir;
  const std::filesystem::path path = dir / "db.mocap";
  const Motion versions[2] = {RandomMotion(10, RandomMotionOptions{8, 8, 150, 150, 0.0}),
                              RandomMotion(11, RandomMotionOptions{8, 8, 150, 150, 0.0})};
  {
    auto writer = OpenWriter(path);
    ASSERT_TRUE(writer->Put("walk", versions[0], MakeLayout("full")).ok());
    ASSERT_TRUE(writer->Commit().ok());
  }
  auto reader = OpenReader(path);
  std::mutex handover_mutex;
  DatabaseSnapshot handover = reader->GetSnapshot();
  std::atomic<bool> writer_done{false};
  std::atomic<int> failures{0};

  std::thread writer_thread([&] {
    auto writer = Database::Open(path.string(), OpenOptions{.read_only = false});
    if (!writer.ok()) {
      failures++;
      writer_done = true;
      return;
    }
    for (int round = 1; round <= 40; ++round) {
      if (!(*writer)->Put("walk", versions[round % 2], MakeLayout("full"), true).ok() ||
          !(*writer)->Commit().ok() || (round % 8 == 0 && !(*writer)->Compact().ok())) {
        failures++;
      }
    }
    writer_done = true;
  });
  std::vector<std::thread> readers;
  for (int t = 0; t < 3; ++t) {
    readers.emplace_back([&] {
      std::optional<RotationView> kept;
      int kept_version = -1;
      for (int round = 0; round < 300; ++round) {
        DatabaseSnapshot snapshot;
        {
          std::lock_guard<std::mutex> lock(handover_mutex);
          snapshot = handover;
        }
        auto ref = reader->Find("walk", snapshot);
        if (!ref.ok()) {
          failures++;
          continue;
        }
        std::vector<Quat> rotations = AllRotations(*reader, *ref);
        const int version = SameRotations(rotations, versions[0])   ? 0
                            : SameRotations(rotations, versions[1]) ? 1
                                                                    : -1;
        if (version < 0) failures++;
        // The view kept from an earlier round still reads its own version.
        if (kept && kept_version >= 0) {
          for (uint32_t f = 0; f < kept->size(); ++f) {
            if (!SameBits((*kept)[f], versions[kept_version].rotation(f, 1))) failures++;
          }
        }
        auto view = reader->Rotations(*ref, 1, {0, ref->frame_count()});
        if (!view.ok()) {
          failures++;
          continue;
        }
        kept = std::move(*view);
        kept_version = version;
      }
    });
  }
  int refreshes = 0;
  while (!writer_done || refreshes < 200) {
    if (!reader->Refresh().ok()) failures++;
    DatabaseSnapshot latest = reader->GetSnapshot();
    {
      std::lock_guard<std::mutex> lock(handover_mutex);
      handover = std::move(latest);
    }
    ++refreshes;
  }
  writer_thread.join();
  for (std::thread& thread : readers) thread.join();
  EXPECT_EQ(failures.load(), 0);
}

}  // namespace
}  // namespace mocapdb::testing
