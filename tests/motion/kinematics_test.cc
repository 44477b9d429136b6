#include "motion/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mocapdb/bvh_reader.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

void ExpectNear(const Vec3& actual, const Vec3& expected, float tolerance = 1e-4f) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.z, expected.z, tolerance);
}

float Distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   (a.z - b.z) * (a.z - b.z));
}

Motion ReadOrDie(const std::string& text) {
  auto document = ReadBvh(text);
  EXPECT_TRUE(document.ok()) << document.status().ToString();
  return document.ok() ? document->motion : Motion{};
}

// Root at channel position (1, 2, 3) despite OFFSET (10, 20, 30), turned 90
// degrees about Z; Arm 10 up from it; Hand 5 up from Arm, which turns 90 about X.
constexpr const char* kChain =
    "HIERARCHY\n"
    "ROOT Root\n{\n  OFFSET 10 20 30\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
    "  JOINT Arm\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 Zrotation Yrotation Xrotation\n"
    "    JOINT Hand\n    {\n      OFFSET 0 5 0\n      CHANNELS 0\n"
    "      End Site\n      {\n        OFFSET 1 0 0\n      }\n    }\n  }\n}\n"
    "MOTION\nFrames: 1\nFrame Time: 0.1\n"
    "1 2 3 90 0 0 0 0 90\n";

TEST(Kinematics, KnownChainGivesKnownPositions) {
  Motion motion = ReadOrDie(kChain);
  ASSERT_EQ(motion.joint_count(), 3u);
  std::vector<Vec3> positions(3);
  std::vector<Quat> rotations(3);
  GlobalPose(motion, 0, positions, rotations);
  ExpectNear(positions[0], Vec3{1, 2, 3});   // channels replace the OFFSET
  ExpectNear(positions[1], Vec3{-9, 2, 3});  // Rz(90) (0, 10, 0) = (-10, 0, 0)
  ExpectNear(positions[2], Vec3{-9, 2, 8});  // Rz(90) Rx(90) (0, 5, 0) = (0, 0, 5)
  std::vector<Vec3> sites(1);
  EndSitePositions(*motion.skeleton, positions, rotations, sites);
  ExpectNear(sites[0], Vec3{-9, 3, 8});  // Rz(90) Rx(90) (1, 0, 0) = (0, 1, 0)
}

TEST(Kinematics, PositionChannelsReplaceOnlyTheirOwnAxes) {
  Joint joint;
  joint.offset = Vec3{10, 20, 30};
  joint.channels = {Channel::kZrotation, Channel::kYposition};
  ExpectNear(LocalTranslation(joint, Vec3{0, 5, 0}), Vec3{10, 5, 30}, 0.0f);
  joint.channels = {Channel::kXposition, Channel::kZposition};
  ExpectNear(LocalTranslation(joint, Vec3{-1, 0, -3}), Vec3{-1, 20, -3}, 0.0f);
}

TEST(Kinematics, GlobalPositionsIsFrameMajorOverTheRange) {
  std::string text = kChain;
  text.replace(text.find("Frames: 1"), 9, "Frames: 2");
  text += "4 5 6 0 0 0 0 0 0\n";
  Motion motion = ReadOrDie(text);
  std::vector<Vec3> positions = GlobalPositions(motion, FrameRange{1, 2});
  ASSERT_EQ(positions.size(), 3u);
  ExpectNear(positions[0], Vec3{4, 5, 6});
  ExpectNear(positions[1], Vec3{4, 15, 6});
  ExpectNear(positions[2], Vec3{4, 20, 6});
}

// A law on real data: a joint without position channels stays at its OFFSET's
// length from its parent in every frame.
TEST(Kinematics, BoneLengthsArePreservedOnSharedFiles) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  for (const char* name :
       {"bvh/cmu-hahne/02_01.bvh", "bvh/dialects/pymo_walk.bvh", "bvh/cmu-iclone/006/006_01.bvh"}) {
    SCOPED_TRACE(name);
    auto document = ReadBvhFile((data / name).string());
    ASSERT_TRUE(document.ok()) << document.status().ToString();
    const Motion& motion = document->motion;
    const Skeleton& skeleton = *motion.skeleton;
    std::vector<Vec3> positions = GlobalPositions(motion, FrameRange{0, motion.frame_count});
    const size_t joints = skeleton.joint_count();
    for (uint32_t f = 0; f < motion.frame_count; f += 7) {
      for (size_t j = 0; j < joints; ++j) {
        const Joint& joint = skeleton.joint(j);
        if (joint.parent < 0 || joint.translation_slot >= 0) continue;
        float expected = Distance(joint.offset, Vec3{});
        float actual = Distance(positions[f * joints + j], positions[f * joints + joint.parent]);
        ASSERT_NEAR(actual, expected, 1e-4f * (1.0f + expected)) << "joint " << joint.name;
      }
    }
  }
}

}  // namespace
}  // namespace mocapdb
