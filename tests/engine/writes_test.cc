// Put, replace, refuse, Delete, sections, Keys and Stats; what a reader sees
// before and after a writer commits.
#include <gtest/gtest.h>

#include <cstring>

#include "mocapdb/database.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

std::span<const std::byte> Bytes(const std::string& text) {
  return std::as_bytes(std::span<const char>(text.data(), text.size()));
}

TEST(Writes, PutOfAnExistingKeyIsRefusedUnlessReplaced) {
  TempDir dir;
  auto db = OpenWriter(dir / "db.mocap");
  Motion first = RandomMotion(1);
  Motion second = RandomMotion(2);
  ASSERT_TRUE(db->Put("walk", first, MakeLayout("full")).ok());
  Status refused = db->Put("walk", second, MakeLayout("full"));
  EXPECT_TRUE(refused.IsInvalidArgument()) << refused.ToString();
  EXPECT_NE(refused.message().find("already exists"), std::string_view::npos);
  ASSERT_TRUE(db->Commit().ok());
  EXPECT_TRUE(db->Put("walk", second, MakeLayout("full")).IsInvalidArgument());
  ASSERT_TRUE(db->Put("walk", second, MakeLayout("frame:10"), /*replace=*/true).ok());
  ASSERT_TRUE(db->Commit().ok());
  auto ref = db->Find("walk");
  ASSERT_TRUE(ref.ok());
  auto motion = db->ReadMotion(*ref, FrameRange{0, ref->frame_count()});
  ASSERT_TRUE(motion.ok());
  ExpectSameFrames(second, FrameRange{0, second.frame_count}, *motion);
  EXPECT_EQ(db->Stats().motion_count, 1u);
}

TEST(Writes, StagedChangesAreInvisibleUntilCommitAndLostWithoutIt) {
  TempDir dir;
  {
    auto db = OpenWriter(dir / "db.mocap");
    ASSERT_TRUE(db->Put("a", RandomMotion(3), MakeLayout("joint")).ok());
    EXPECT_TRUE(db->Find("a").status().IsNotFound());
    ASSERT_TRUE(db->Commit().ok());
    EXPECT_TRUE(db->Find("a").ok());
    ASSERT_TRUE(db->Put("b", RandomMotion(4), MakeLayout("joint")).ok());
  }
  auto db = OpenWriter(dir / "db.mocap");
  EXPECT_TRUE(db->Find("a").ok());
  EXPECT_TRUE(db->Find("b").status().IsNotFound());
  EXPECT_TRUE(db->Check().ok());
}

TEST(Writes, DeleteRemovesAKeyAndUnknownKeysAreNotFound) {
  TempDir dir;
  auto db = OpenWriter(dir / "db.mocap");
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(db->Put(NumberedKey("k", i), RandomMotion(i), MakeLayout("frame:10")).ok());
  }
  ASSERT_TRUE(db->Commit().ok());
  EXPECT_TRUE(db->Delete("nope").IsNotFound());
  ASSERT_TRUE(db->Delete("k7").ok());
  ASSERT_TRUE(db->Commit().ok());
  EXPECT_TRUE(db->Find("k7").status().IsNotFound());
  std::vector<std::string> keys = db->Keys();
  EXPECT_EQ(keys.size(), 19u);
  EXPECT_TRUE(std::is_sorted(keys.begin(), keys.end()));
  EXPECT_TRUE(db->Find("k8").ok());
  EXPECT_TRUE(db->Check().ok());
}

TEST(Writes, EqualSkeletonsAreStoredOnce) {
  TempDir dir;
  auto db = OpenWriter(dir / "db.mocap");
  Motion motion = RandomMotion(8);
  for (int i = 0; i < 5; ++i)
    ASSERT_TRUE(db->Put(NumberedKey("m", i), motion, MakeLayout("full")).ok());
  ASSERT_TRUE(db->Put("other", RandomMotion(9), MakeLayout("full")).ok());
  ASSERT_TRUE(db->Commit().ok());
  ASSERT_TRUE(db->Put("m5", motion, MakeLayout("joint")).ok());
  ASSERT_TRUE(db->Commit().ok());
  EXPECT_EQ(db->Stats().skeleton_count, 2u);
  auto a = db->Find("m0");
  auto b = db->Find("m5");
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->skeleton_id(), b->skeleton_id());
  auto skeleton_a = db->GetSkeleton(*a);
  auto skeleton_b = db->GetSkeleton(*b);
  ASSERT_TRUE(skeleton_a.ok() && skeleton_b.ok());
  EXPECT_EQ(skeleton_a->get(), skeleton_b->get());
  EXPECT_TRUE(**skeleton_a == *motion.skeleton);
}

TEST(Writes, SectionsAreReplacedAtomicallyAndAligned) {
  TempDir dir;
  auto db = OpenWriter(dir / "db.mocap");
  ASSERT_TRUE(db->PutSection("phase-index", Bytes("version one")).ok());
  EXPECT_TRUE(db->Section("phase-index").status().IsNotFound());
  ASSERT_TRUE(db->Commit().ok());
  auto reader = OpenReader(dir / "db.mocap");
  ASSERT_TRUE(db->PutSection("phase-index", Bytes("version two, longer")).ok());
  ASSERT_TRUE(db->PutSection("another", Bytes("x")).ok());
  ASSERT_TRUE(db->Commit().ok());
  auto old_bytes = reader->Section("phase-index");
  ASSERT_TRUE(old_bytes.ok());
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(old_bytes->data()), old_bytes->size()),
            "version one");
  ASSERT_TRUE(reader->Refresh().ok());
  auto new_bytes = reader->Section("phase-index");
  ASSERT_TRUE(new_bytes.ok());
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(new_bytes->data()), new_bytes->size()),
            "version two, longer");
  EXPECT_EQ(reinterpret_cast<uintptr_t>(new_bytes->data()) % 64, 0u);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(old_bytes->data()), old_bytes->size()),
            "version one");
  ASSERT_TRUE(db->DeleteSection("another").ok());
  EXPECT_TRUE(db->DeleteSection("never").IsNotFound());
  ASSERT_TRUE(db->Commit().ok());
  EXPECT_TRUE(db->Section("another").status().IsNotFound());
  EXPECT_TRUE(db->Section("phase-index").ok());
}

TEST(Writes, ReadOnlyHandlesRefuseWritesAndSecondWritersAreBusy) {
  TempDir dir;
  auto writer = OpenWriter(dir / "db.mocap");
  ASSERT_TRUE(writer->Put("a", RandomMotion(1), MakeLayout("full")).ok());
  ASSERT_TRUE(writer->Commit().ok());
  auto reader = OpenReader(dir / "db.mocap");
  EXPECT_TRUE(reader->Put("b", RandomMotion(2), MakeLayout("full")).IsInvalidArgument());
  OpenOptions options;
  options.read_only = false;
  auto second = Database::Open((dir / "db.mocap").string(), options);
  ASSERT_FALSE(second.ok());
  EXPECT_TRUE(second.status().IsBusy()) << second.status().ToString();
  EXPECT_NE(second.status().message().find("db.mocap"), std::string_view::npos);
  writer.reset();
  auto third = Database::Open((dir / "db.mocap").string(), options);
  EXPECT_TRUE(third.ok()) << third.status().ToString();
}

TEST(Writes, OpeningAMissingOrForeignFileIsAClearError) {
  TempDir dir;
  auto missing = Database::Open((dir / "none.mocap").string());
  EXPECT_TRUE(missing.status().IsNotFound()) << missing.status().ToString();
  WriteFileOrDie(dir / "text.mocap", std::string(20000, 'x'));
  auto foreign = Database::Open((dir / "text.mocap").string());
  ASSERT_FALSE(foreign.ok());
  EXPECT_TRUE(foreign.status().IsCorruption());
  EXPECT_NE(foreign.status().message().find("not a mocapdb database"), std::string_view::npos)
      << foreign.status().ToString();
  WriteFileOrDie(dir / "empty.mocap", "");
  EXPECT_TRUE(Database::Open((dir / "empty.mocap").string()).status().IsCorruption());
}

TEST(Writes, BadPutsAreRefusedWithAMessage) {
  TempDir dir;
  auto db = OpenWriter(dir / "db.mocap");
  Motion motion = RandomMotion(1);
  EXPECT_TRUE(db->Put("", motion, MakeLayout("full")).IsInvalidArgument());
  EXPECT_TRUE(db->Put(std::string(5000, 'k'), motion, MakeLayout("full")).IsInvalidArgument());
  Motion broken = motion;
  broken.rotations.pop_back();
  if (broken.frame_count > 0) {
    EXPECT_TRUE(db->Put("b", broken, MakeLayout("full")).IsInvalidArgument());
  }
  Layout bad = MakeLayout("full");
  bad.mode = AccessMode::kByFrame;
  bad.frames_per_block = 0;
  EXPECT_TRUE(db->Put("c", motion, bad).IsInvalidArgument());
}

TEST(Writes, StatsCountMotionsFragmentsAndGenerations) {
  TempDir dir;
  auto db = OpenWriter(dir / "db.mocap");
  RandomMotionOptions options{4, 4, 100, 100, 0.0};
  ASSERT_TRUE(db->Put("a", RandomMotion(1, options), MakeLayout("frame:10")).ok());
  ASSERT_TRUE(db->Put("b", RandomMotion(2, options), MakeLayout("joint-frame:10")).ok());
  ASSERT_TRUE(db->Commit().ok());
  DatabaseStats stats = db->Stats();
  EXPECT_EQ(stats.motion_count, 2u);
  EXPECT_EQ(stats.fragment_count, 10u + 40u);
  EXPECT_EQ(stats.generation, 2u);
  EXPECT_LE(stats.live_bytes, stats.file_bytes);
}

}  // namespace
}  // namespace mocapdb::testing
