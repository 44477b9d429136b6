// The paper's online change of access mode: Relayout while readers read, in
// this process and through Refresh; Compact reclaims the old versions.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "mocapdb/database.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

TEST(Relayout, ReadersKeepTheOldLayoutUntilRefreshThenSeeTheNew) {
  TempDir dir;
  auto writer = OpenWriter(dir / "db.mocap");
  Motion motion = RandomMotion(21, RandomMotionOptions{6, 6, 250, 250, 0.3});
  ASSERT_TRUE(writer->Put("walk", motion, MakeLayout("full")).ok());
  ASSERT_TRUE(writer->Commit().ok());
  auto reader = OpenReader(dir / "db.mocap");
  auto before = reader->Find("walk");
  ASSERT_TRUE(before.ok());
  auto old_view = reader->Rotations(*before, 3, FrameRange{0, 250});
  ASSERT_TRUE(old_view.ok());

  ASSERT_TRUE(writer->Relayout("walk", MakeLayout("joint-frame:10")).ok());
  ASSERT_TRUE(writer->Commit().ok());
  auto still = reader->Find("walk");
  ASSERT_TRUE(still.ok());
  EXPECT_EQ(LayoutName(still->layout()), "full");
  ASSERT_TRUE(reader->Refresh().ok());
  auto after = reader->Find("walk");
  ASSERT_TRUE(after.ok());
  EXPECT_EQ(LayoutName(after->layout()), "joint-frame:10");
  auto read = reader->ReadMotion(*after, FrameRange{0, 250});
  ASSERT_TRUE(read.ok());
  ExpectSameFrames(motion, FrameRange{0, 250}, *read);
  // The MotionRef and view taken before the refresh still read the old bytes.
  auto old_read = reader->ReadMotion(*before, FrameRange{0, 250});
  ASSERT_TRUE(old_read.ok());
  ExpectSameFrames(motion, FrameRange{0, 250}, *old_read);
  for (uint32_t f = 0; f < 250; ++f) ASSERT_TRUE(SameBits((*old_view)[f], motion.rotation(f, 3)));
}

TEST(Relayout, ToTheSameLayoutChangesNothingAndStagedKeysAreRefused) {
  TempDir dir;
  auto db = OpenWriter(dir / "db.mocap");
  ASSERT_TRUE(db->Put("a", RandomMotion(2), MakeLayout("frame:10")).ok());
  EXPECT_TRUE(db->Relayout("a", MakeLayout("full")).IsInvalidArgument());
  ASSERT_TRUE(db->Commit().ok());
  uint64_t generation = db->Stats().generation;
  ASSERT_TRUE(db->Relayout("a", MakeLayout("frame:10")).ok());
  ASSERT_TRUE(db->Commit().ok());
  EXPECT_EQ(db->Stats().generation, generation);
  EXPECT_TRUE(db->Relayout("missing", MakeLayout("full")).IsNotFound());
}

TEST(Relayout, AnotherThreadReadingWhileRelayoutCommitsSeesOnlyWholeStates) {
  TempDir dir;
  auto writer = OpenWriter(dir / "db.mocap");
  Motion motion = RandomMotion(31, RandomMotionOptions{10, 10, 600, 600, 0.2});
  ASSERT_TRUE(writer->Put("walk", motion, MakeLayout("full")).ok());
  ASSERT_TRUE(writer->Commit().ok());
  std::atomic<bool> done{false};
  std::atomic<int> reads{0};
  std::atomic<int> failures{0};
  std::thread reader_thread([&] {
    auto reader = OpenReader(dir / "db.mocap");
    while (!done.load()) {
      if (!reader->Refresh().ok()) failures++;
      auto ref = reader->Find("walk");
      if (!ref.ok()) {
        failures++;
        continue;
      }
      auto read = reader->ReadMotion(*ref, FrameRange{0, ref->frame_count()});
      if (!read.ok() || read->rotations.size() != motion.rotations.size() ||
          std::memcmp(read->rotations.data(), motion.rotations.data(),
                      motion.rotations.size() * sizeof(Quat)) != 0) {
        failures++;
      }
      reads++;
    }
  });
  const char* modes[] = {"joint", "frame:7", "joint-frame:10", "full", "frame:100"};
  for (int round = 0; round < 20; ++round) {
    Layout layout = MakeLayout(modes[round % 5], round % 3 == 0 ? "zstd:1" : "none");
    ASSERT_TRUE(writer->Relayout("walk", layout).ok());
    ASSERT_TRUE(writer->Commit().ok());
  }
  while (reads.load() < 5) std::this_thread::yield();
  done = true;
  reader_thread.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_GT(reads.load(), 0);
}

TEST(Compact, KeepsEveryMotionAndSectionAndShrinksTheFile) {
  TempDir dir;
  auto db = OpenWriter(dir / "db.mocap");
  std::vector<Motion> motions;
  for (int i = 0; i < 8; ++i) {
    motions.push_back(RandomMotion(100 + i));
    ASSERT_TRUE(db->Put(NumberedKey("m", i), motions.back(), MakeLayout("frame:10")).ok());
  }
  std::string payload = "the phase index";
  ASSERT_TRUE(
      db->PutSection("phases", std::as_bytes(std::span<const char>(payload.data(), payload.size())))
          .ok());
  ASSERT_TRUE(db->Commit().ok());
  for (int round = 0; round < 4; ++round) {
    for (int i = 0; i < 8; ++i) {
      ASSERT_TRUE(db->Relayout(NumberedKey("m", i), MakeLayout(round % 2 ? "joint" : "full")).ok());
    }
    ASSERT_TRUE(db->Commit().ok());
  }
  ASSERT_TRUE(db->Delete("m3").ok());
  ASSERT_TRUE(db->Commit().ok());
  auto reader = OpenReader(dir / "db.mocap");
  auto old_ref = reader->Find("m1");
  ASSERT_TRUE(old_ref.ok());
  uint64_t before = db->Stats().file_bytes;
  ASSERT_TRUE(db->Compact().ok());
  DatabaseStats stats = db->Stats();
  EXPECT_LT(stats.file_bytes, before / 2);
  EXPECT_EQ(stats.motion_count, 7u);
  EXPECT_TRUE(db->Check().ok());
  for (int i = 0; i < 8; ++i) {
    auto ref = db->Find(NumberedKey("m", i));
    if (i == 3) {
      EXPECT_TRUE(ref.status().IsNotFound());
      continue;
    }
    ASSERT_TRUE(ref.ok());
    auto motion = db->ReadMotion(*ref, FrameRange{0, ref->frame_count()});
    ASSERT_TRUE(motion.ok());
    ExpectSameFrames(motions[i], FrameRange{0, motions[i].frame_count}, *motion);
  }
  auto section = db->Section("phases");
  ASSERT_TRUE(section.ok());
  EXPECT_EQ(section->size(), payload.size());
  // The reader keeps the old file until it refreshes, then follows the new inode.
  auto old_motion = reader->ReadMotion(*old_ref, FrameRange{0, old_ref->frame_count()});
  ASSERT_TRUE(old_motion.ok());
  ExpectSameFrames(motions[1], FrameRange{0, motions[1].frame_count}, *old_motion);
  ASSERT_TRUE(reader->Refresh().ok());
  EXPECT_EQ(reader->Stats().file_bytes, stats.file_bytes);
  EXPECT_TRUE(reader->Find("m1").ok());
  // The writer still holds the lock on the new file.
  OpenOptions options;
  options.read_only = false;
  EXPECT_TRUE(Database::Open((dir / "db.mocap").string(), options).status().IsBusy());
  // And keeps writing to it.
  ASSERT_TRUE(db->Put("new", RandomMotion(1), MakeLayout("full")).ok());
  ASSERT_TRUE(db->Commit().ok());
  db.reset();
  auto reopened = OpenReader(dir / "db.mocap");
  EXPECT_TRUE(reopened->Find("new").ok());
  EXPECT_TRUE(reopened->Check().ok());
}

}  // namespace
}  // namespace mocapdb::testing
