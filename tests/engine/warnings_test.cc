// The warnings record (spec/format.md 3.4.1): stored with the motion, read back
// in order, carried by relayout and compaction, bounded, and checked.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "mocapdb/database.h"
#include "tests/support/database_test_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

const std::vector<std::string> kTwoWarnings = {
    "walk.bvh:6:9: Frames: says 250 but the data has 1 frame", "walk.bvh:9:1: second warning"};

TEST(Warnings, StoredWithTheMotionInEveryLayoutAndKeptByRelayoutAndCompact) {
  TempDir dir;
  const auto path = dir / "db.mocap";
  const Motion motion = RandomMotion(7);
  {
    auto db = OpenWriter(path);
    ASSERT_NE(db, nullptr);
    for (const Layout& layout : AllLayouts()) {
      const std::string key = "w/" + LayoutName(layout);
      ASSERT_TRUE(db->Put(key, motion, layout, false, kTwoWarnings).ok());
    }
    ASSERT_TRUE(db->Put("quiet", motion, MakeLayout("full")).ok());
    ASSERT_TRUE(db->Commit().ok());
    ASSERT_TRUE(db->Relayout("w/full", MakeLayout("joint-frame:10", "zstd")).ok());
    ASSERT_TRUE(db->Commit().ok());
    ASSERT_TRUE(db->Compact().ok());
  }
  auto db = OpenReader(path);
  ASSERT_NE(db, nullptr);
  EXPECT_TRUE(db->Check().ok());
  for (const std::string& key : db->Keys()) {
    auto ref = db->Find(key);
    ASSERT_TRUE(ref.ok());
    auto warnings = db->Warnings(*ref);
    ASSERT_TRUE(warnings.ok()) << warnings.status().ToString();
    EXPECT_EQ(*warnings, key == "quiet" ? std::vector<std::string>{} : kTwoWarnings) << key;
    auto back = db->ReadMotion(*ref, FrameRange{0, ref->frame_count()});
    ASSERT_TRUE(back.ok()) << key;
    ExpectSameFrames(motion, FrameRange{0, motion.frame_count}, *back);
  }
  EXPECT_EQ(LayoutName(db->Find("w/full")->layout()),
            LayoutName(MakeLayout("joint-frame:10", "zstd")));
}

TEST(Warnings, ManyOrLongWarningsAreBoundedAndTheCutIsCounted) {
  TempDir dir;
  auto db = OpenWriter(dir / "db.mocap");
  ASSERT_NE(db, nullptr);
  std::vector<std::string> many;
  for (int i = 0; i < 100; ++i) many.push_back(NumberedKey("warning ", i));
  many[0] = std::string(5000, 'x');
  ASSERT_TRUE(db->Put("many", RandomMotion(3), MakeLayout("full"), false, many).ok());
  ASSERT_TRUE(db->Commit().ok());
  auto warnings = db->Warnings(*db->Find("many"));
  ASSERT_TRUE(warnings.ok());
  ASSERT_EQ(warnings->size(), 64u);
  EXPECT_EQ((*warnings)[0], std::string(1021, 'x') + "...");
  EXPECT_EQ((*warnings)[62], "warning 62");
  EXPECT_EQ((*warnings)[63], "... and 37 more warnings (not stored)");
}

TEST(Warnings, ADamagedRecordIsCorruptionNamingTheMotion) {
  TempDir dir;
  const auto path = dir / "db.mocap";
  uint64_t record_at = 0;
  {
    auto db = OpenWriter(path);
    ASSERT_NE(db, nullptr);
    ASSERT_TRUE(db->Put("walk", RandomMotion(5), MakeLayout("full"), false, kTwoWarnings).ok());
    ASSERT_TRUE(db->Commit().ok());
  }
  const std::string bytes = ReadFileOrDie(path);
  record_at = bytes.find(kTwoWarnings[1]);
  ASSERT_NE(record_at, std::string::npos);
  {
    std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(static_cast<std::streamoff>(record_at));
    file.put('W');
  }
  auto db = OpenReader(path);
  ASSERT_NE(db, nullptr);
  auto ref = db->Find("walk");
  ASSERT_TRUE(ref.ok());
  auto warnings = db->Warnings(*ref);
  ASSERT_FALSE(warnings.ok());
  EXPECT_TRUE(warnings.status().IsCorruption());
  EXPECT_NE(warnings.status().message().find("motion 'walk'"), std::string::npos)
      << warnings.status().ToString();
}

}  // namespace
}  // namespace mocapdb::testing
