// ComputeWorldPoses of a stored motion (through Database::Get) equals that of
// the motion in memory, bit for bit, in every layout.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/database.h"
#include "mocapdb/kinematics.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

TEST(StoredWorldPoses, EqualTheInMemoryMotionsInEveryLayout) {
  TempDir dir;
  auto db =
      Database::Open((dir / "db.mocap").string(), {.read_only = false, .create_if_missing = true});
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  // 5,000 frames: more than one 4,096-frame batch of the stored path.
  const Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 5000, 11);
  const std::vector<std::string> layouts = {"full", "frame:64", "joint", "joint-frame:100"};
  for (const std::string& name : layouts) {
    Layout layout = *ParseAccessMode(name);
    ASSERT_TRUE((*db)->Put(name, motion, layout).ok());
  }
  Layout compressed = *ParseAccessMode("frame:256");
  ASSERT_TRUE(ParseCompression("zstd", &compressed).ok());
  ASSERT_TRUE((*db)->Put("zstd", motion, compressed).ok());
  ASSERT_TRUE((*db)->Commit().ok());

  const std::vector<uint32_t> subset = {20, 3, 0, 30};
  const FrameRange range{4000, 4200};
  std::vector<Vec3> expected(range.size() * subset.size());
  std::vector<Quat> expected_rotations(expected.size());
  ASSERT_TRUE(ComputeWorldPoses(motion, {range, subset}, {expected, expected_rotations}).ok());
  std::vector<Vec3> all(size_t{motion.frame_count} * motion.joint_count());
  ASSERT_TRUE(ComputeWorldPoses(motion, {{0, motion.frame_count}, {}}, {all, {}}).ok());
  for (const char* key : {"full", "frame:64", "joint", "joint-frame:100", "zstd"}) {
    SCOPED_TRACE(key);
    auto ref = (*db)->Find(key);
    ASSERT_TRUE(ref.ok());
    std::vector<Vec3> positions(expected.size());
    std::vector<Quat> rotations(expected.size());
    ASSERT_TRUE(ComputeWorldPoses(**db, *ref, {range, subset}, {positions, rotations}).ok());
    EXPECT_EQ(positions, expected);
    EXPECT_EQ(rotations, expected_rotations);
    std::vector<Vec3> stored_all(all.size());
    ASSERT_TRUE(
        ComputeWorldPoses(**db, *ref, {{0, motion.frame_count}, {}}, {stored_all, {}}).ok());
    EXPECT_EQ(stored_all, all);
  }
  auto ref = (*db)->Find("full");
  std::vector<Vec3> one(subset.size());
  EXPECT_EQ(ComputeWorldPoses(**db, *ref, {{0, 5001}, subset}, {one, {}}).code(),
            Status::Code::kInvalidArgument);
  EXPECT_FALSE(ComputeWorldPoses(**db, MotionRef{}, {{0, 1}, subset}, {one, {}}).ok());
}

}  // namespace
}  // namespace mocapdb::testing
