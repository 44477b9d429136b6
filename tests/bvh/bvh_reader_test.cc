// The BVH reader on small inline texts: the structure it builds and every
// dialect quirk of spec/bvh.md section 3.
#include "mocapdb/bvh_reader.h"

#include <gtest/gtest.h>

#include "motion/euler.h"
#include "tests/bvh/bvh_test_texts.h"

namespace mocapdb {
namespace {

using testing::kMinimalBvh;
using testing::Replace;
using testing::WithLineBreaks;

BvhDocument ReadOrDie(const std::string& text) {
  auto document = ReadBvh(text);
  EXPECT_TRUE(document.ok()) << document.status().ToString();
  if (!document.ok()) return BvhDocument{};
  return std::move(document).value();
}

QuatD Euler(std::initializer_list<uint8_t> axes, std::initializer_list<double> degrees) {
  RotationOrder order;
  for (uint8_t axis : axes) order.axes[order.count++] = axis;
  return EulerToQuatD(order, std::data(degrees));
}

void ExpectRotation(const Quat& actual, const QuatD& expected) {
  EXPECT_LT(GeodesicAngleD(ToQuatD(actual), expected), 1e-6);
  EXPECT_GE(actual.w, 0.0f);
}

void ExpectSameMotion(const Motion& a, const Motion& b) {
  ASSERT_TRUE(a.skeleton && b.skeleton);
  EXPECT_TRUE(*a.skeleton == *b.skeleton);
  EXPECT_EQ(a.frame_count, b.frame_count);
  EXPECT_EQ(a.frame_time, b.frame_time);
  EXPECT_EQ(a.rotations, b.rotations);
  EXPECT_EQ(a.translations, b.translations);
}

TEST(BvhReader, BuildsSkeletonAndMotionOfMinimalFile) {
  BvhDocument document = ReadOrDie(kMinimalBvh);
  const Motion& motion = document.motion;
  const Skeleton& skeleton = *motion.skeleton;
  ASSERT_EQ(skeleton.joint_count(), 2u);
  EXPECT_EQ(skeleton.joint(0).name, "Hips");
  EXPECT_EQ(skeleton.joint(0).parent, -1);
  EXPECT_EQ(skeleton.joint(1).name, "Chest");
  EXPECT_EQ(skeleton.joint(1).parent, 0);
  EXPECT_EQ(skeleton.joint(1).offset, (Vec3{0, 10, 0}));
  EXPECT_EQ(skeleton.joint(0).channels.size(), 6u);
  EXPECT_EQ(skeleton.joint(1).channels[0], Channel::kZrotation);
  ASSERT_EQ(skeleton.end_sites().size(), 1u);
  EXPECT_EQ(skeleton.end_sites()[0].parent, 1);
  EXPECT_EQ(skeleton.end_sites()[0].offset, (Vec3{0, 5, 0}));
  EXPECT_EQ(skeleton.channel_count(), 9u);
  EXPECT_EQ(motion.frame_count, 2u);
  EXPECT_DOUBLE_EQ(motion.frame_time, 0.0083333);
  EXPECT_EQ(motion.RootPosition(0), (Vec3{1, 2, 3}));
  EXPECT_EQ(motion.RootPosition(1), (Vec3{4, 5, 6}));
  ExpectRotation(motion.rotation(0, 0), Euler({2, 1, 0}, {30, 0, 0}));
  ExpectRotation(motion.rotation(1, 0), Euler({2, 1, 0}, {0, 90, 0}));
  ExpectRotation(motion.rotation(1, 1), Euler({2, 1, 0}, {0, 0, 45}));
  EXPECT_TRUE(document.warnings.empty());
}

TEST(BvhReader, ForestValuesRunDepthFirstAcrossRoots) {
  BvhDocument document = ReadOrDie(
      "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xposition\n"
      "JOINT A2\n{\nOFFSET 1 0 0\nCHANNELS 1 Zrotation\n}\n}\n"
      "ROOT B\n{\nOFFSET 5 0 0\nCHANNELS 2 Yposition Yrotation\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.1\n7 10 8 20\n");
  const Motion& motion = document.motion;
  ASSERT_EQ(motion.skeleton->joint_count(), 3u);
  EXPECT_EQ(motion.skeleton->joint(2).name, "B");
  EXPECT_EQ(motion.skeleton->joint(2).parent, -1);
  EXPECT_EQ(motion.translation(0, 0), (Vec3{7, 0, 0}));
  EXPECT_EQ(motion.translation(0, 1), (Vec3{0, 8, 0}));
  ExpectRotation(motion.rotation(0, 1), Euler({2}, {10}));
  ExpectRotation(motion.rotation(0, 2), Euler({1}, {20}));
}

TEST(BvhReader, AcceptsZeroToSixChannelsInAnyOrderOnAnyJoint) {
  BvhDocument document = ReadOrDie(
      "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 0\n"
      "JOINT Two\n{\nOFFSET 0 1 0\nCHANNELS 2 Yposition Xrotation\n"
      "JOINT Six\n{\nOFFSET 0 2 0\n"
      "CHANNELS 6 Zrotation Xposition Yrotation Zposition Xrotation Yposition\n"
      "End Site\n{\nOFFSET 0 1 0\n}\n}\n}\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.1\n-3 15 10 1 20 2 30 3\n");
  const Motion& motion = document.motion;
  const Skeleton& skeleton = *motion.skeleton;
  ASSERT_EQ(skeleton.joint_count(), 3u);
  EXPECT_TRUE(skeleton.joint(0).channels.empty());
  ASSERT_EQ(skeleton.translated_joints().size(), 2u);
  EXPECT_EQ(skeleton.joint(1).translation_slot, 0);
  EXPECT_EQ(motion.translation(0, 0), (Vec3{0, -3, 0}));
  EXPECT_EQ(motion.translation(0, 1), (Vec3{1, 3, 2}));
  EXPECT_EQ(motion.rotation(0, 0), Quat::Identity());
  ExpectRotation(motion.rotation(0, 1), Euler({0}, {15}));
  ExpectRotation(motion.rotation(0, 2), Euler({2, 1, 0}, {10, 20, 30}));
}

TEST(BvhReader, EndSiteInAnyCaseWithOrWithoutName) {
  std::string text = Replace(kMinimalBvh, "End Site", "End site LeftToe_End");
  BvhDocument document = ReadOrDie(text);
  ASSERT_EQ(document.motion.skeleton->end_sites().size(), 1u);
  EXPECT_EQ(document.motion.skeleton->end_sites()[0].name, "LeftToe_End");
  document = ReadOrDie(Replace(kMinimalBvh, "End Site", "END SITE"));
  EXPECT_EQ(document.motion.skeleton->end_sites()[0].name, "");
}

TEST(BvhReader, KeywordsAndChannelNamesAreCaseInsensitive) {
  std::string text = kMinimalBvh;
  for (auto [from, to] : {std::pair{"HIERARCHY", "hierarchy"},
                          {"ROOT", "Root"},
                          {"JOINT", "joint"},
                          {"OFFSET", "offset"},
                          {"CHANNELS", "Channels"},
                          {"MOTION", "Motion"},
                          {"Frames:", "FRAMES:"},
                          {"Frame Time:", "frame time:"},
                          {"Zrotation", "ZROTATION"}}) {
    text = Replace(text, from, to);
  }
  ExpectSameMotion(ReadOrDie(text).motion, ReadOrDie(kMinimalBvh).motion);
}

TEST(BvhReader, CrlfLoneCrTabsAndTrailingSpacesReadTheSame) {
  Motion reference = ReadOrDie(kMinimalBvh).motion;
  ExpectSameMotion(ReadOrDie(WithLineBreaks(kMinimalBvh, "\r\n")).motion, reference);
  ExpectSameMotion(ReadOrDie(WithLineBreaks(kMinimalBvh, "\r")).motion, reference);
  ExpectSameMotion(ReadOrDie(WithLineBreaks(kMinimalBvh, " \t \r\n")).motion, reference);
  std::string tabs = Replace(kMinimalBvh, "Frames: 2", "Frames:\t2");
  tabs = Replace(tabs, "OFFSET 0 10 0", "\tOFFSET\t0\t10  \t 0");
  tabs = Replace(tabs, "4 5 6 0 90", "4\t5   6\t0 \t90");
  ExpectSameMotion(ReadOrDie(tabs).motion, reference);
}

TEST(BvhReader, NamesKeepColonsDotsSpacesAndNonAscii) {
  std::string text = Replace(kMinimalBvh, "ROOT Hips", "ROOT mixamorig:Hips");
  text = Replace(text, "JOINT Chest", "JOINT Left Arm.001 \xC3\x89paule  ");
  Motion motion = ReadOrDie(text).motion;
  const Skeleton& skeleton = *motion.skeleton;
  EXPECT_EQ(skeleton.joint(0).name, "mixamorig:Hips");
  EXPECT_EQ(skeleton.joint(1).name, "Left Arm.001 \xC3\x89paule");
}

TEST(BvhReader, OpenBraceOnTheNameLine) {
  std::string text = Replace(kMinimalBvh, "JOINT Chest\n  {", "JOINT Chest {");
  ExpectSameMotion(ReadOrDie(text).motion, ReadOrDie(kMinimalBvh).motion);
}

TEST(BvhReader, NumberSpellingsOfRealFiles) {
  std::string text = Replace(kMinimalBvh, "1 2 3 30 0 0 0 0 0",
                             ".5 -.5 +1.5 1.5e-07 -4.0020632E-7 -0.00000 0. 2E1 -0");
  Motion motion = ReadOrDie(text).motion;
  EXPECT_EQ(motion.RootPosition(0), (Vec3{0.5f, -0.5f, 1.5f}));
  ExpectRotation(motion.rotation(0, 0), Euler({2, 1, 0}, {1.5e-07, -4.0020632E-7, -0.0}));
  ExpectRotation(motion.rotation(0, 1), Euler({2, 1, 0}, {0, 20, 0}));
  EXPECT_DOUBLE_EQ(motion.frame_time, 0.0083333);  // written ".0083333" in CMU files
}

TEST(BvhReader, LeadingDotFrameTime) {
  Motion motion = ReadOrDie(Replace(kMinimalBvh, "0.0083333", ".0083333")).motion;
  EXPECT_DOUBLE_EQ(motion.frame_time, 0.0083333);
}

TEST(BvhReader, FramesCountDisagreeingWithDataWarnsAndTrustsData) {
  for (const char* declared : {"Frames: 5", "Frames: 1", "Frames: 99999999999"}) {
    BvhDocument document = ReadOrDie(Replace(kMinimalBvh, "Frames: 2", declared));
    EXPECT_EQ(document.motion.frame_count, 2u);
    ASSERT_EQ(document.warnings.size(), 1u);
    EXPECT_EQ(document.warnings[0].rfind("<bvh>:17:9: Frames: declares", 0), 0u)
        << document.warnings[0];
  }
}

TEST(BvhReader, NoFinalNewline) {
  std::string text = kMinimalBvh;
  text.pop_back();
  ExpectSameMotion(ReadOrDie(text).motion, ReadOrDie(kMinimalBvh).motion);
}

TEST(BvhReader, BlankLinesBetweenAndAfterFramesAreSkipped) {
  std::string text = Replace(kMinimalBvh, "0 0 0 0 0\n", "0 0 0 0 0\n\n   \n");
  text += "\n\t\n";
  BvhDocument document = ReadOrDie(text);
  EXPECT_EQ(document.motion.frame_count, 2u);
  EXPECT_TRUE(document.warnings.empty());
}

TEST(BvhReader, FrameTimeZeroAndOne) {
  EXPECT_EQ(ReadOrDie(Replace(kMinimalBvh, "0.0083333", "0")).motion.frame_time, 0.0);
  EXPECT_EQ(ReadOrDie(Replace(kMinimalBvh, "0.0083333", "1.0")).motion.frame_time, 1.0);
}

TEST(BvhReader, JointWithoutEndSite) {
  std::string text = Replace(kMinimalBvh, "    End Site\n    {\n      OFFSET 0 5 0\n    }\n", "");
  BvhDocument document = ReadOrDie(text);
  EXPECT_TRUE(document.motion.skeleton->end_sites().empty());
  EXPECT_EQ(document.motion.frame_count, 2u);
}

TEST(BvhReader, LinesOfManyKilobytes) {
  constexpr int kJoints = 2000;
  std::string text =
      "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Yrotation Xrotation\n";
  for (int j = 1; j < kJoints; ++j) {
    text += "JOINT J" + std::to_string(j) +
            "\n{\nOFFSET 0 1 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n";
  }
  text += "End Site\n{\nOFFSET 0 1 0\n}\n";
  for (int j = 0; j < kJoints; ++j) text += "}\n";
  text += "MOTION\nFrames: 3\nFrame Time: 0.01\n";
  for (int f = 0; f < 3; ++f) {
    std::string line;
    for (int v = 0; v < 3 * kJoints; ++v) line += "-12.345678 ";
    ASSERT_GT(line.size(), 60000u);
    text += line + "\n";
  }
  BvhReadOptions options;
  options.max_depth = kJoints + 1;
  auto document = ReadBvh(text, options);
  ASSERT_TRUE(document.ok()) << document.status().ToString();
  EXPECT_EQ(document->motion.frame_count, 3u);
  EXPECT_EQ(document->motion.skeleton->joint_count(), size_t{kJoints});
  ExpectRotation(document->motion.rotation(2, kJoints - 1),
                 Euler({0, 1, 2}, {-12.345678, -12.345678, -12.345678}));
}

TEST(BvhReader, UnboundedDepthUsesNoRecursion) {
  constexpr int kDepth = 20000;
  std::string text = "HIERARCHY\n";
  for (int j = 0; j < kDepth; ++j) {
    text += (j == 0 ? "ROOT J" : "JOINT J") + std::to_string(j) +
            "\n{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\n";
  }
  for (int j = 0; j < kDepth; ++j) text += "}\n";
  text += "MOTION\nFrames: 1\nFrame Time: 0.01\n";
  for (int j = 0; j < kDepth; ++j) text += "1 ";
  BvhReadOptions options;
  options.max_depth = kDepth;
  auto document = ReadBvh(text, options);
  ASSERT_TRUE(document.ok()) << document.status().ToString();
  EXPECT_EQ(document->motion.skeleton->joint(kDepth - 1).parent, kDepth - 2);
}

TEST(BvhReader, SkeletonWithoutChannelsHasOneEmptyLinePerFrame) {
  BvhDocument document = ReadOrDie(
      "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION\nFrames: 3\nFrame Time: "
      "0.1\n\n\n\n");
  EXPECT_EQ(document.motion.frame_count, 3u);
  EXPECT_EQ(document.motion.rotations.size(), 3u);
  EXPECT_TRUE(document.warnings.empty());
}

TEST(BvhReader, ByteOrderMarkIsSkipped) {
  ExpectSameMotion(ReadOrDie(std::string("\xEF\xBB\xBF") + kMinimalBvh).motion,
                   ReadOrDie(kMinimalBvh).motion);
}

TEST(BvhReader, RotationsAreCanonical) {
  std::string text = Replace(kMinimalBvh, "1 2 3 30 0 0", "1 2 3 350 0 0");
  EXPECT_GE(ReadOrDie(text).motion.rotation(0, 0).w, 0.0f);
}

}  // namespace
}  // namespace mocapdb
