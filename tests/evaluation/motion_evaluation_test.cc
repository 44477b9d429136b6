// The measures of spec/evaluation.md on constructed BVHs whose sliding and
// jumps are known by hand: two legs of 40 + 40 units at 10 fps, the root
// walking 0.5 units a frame; the expected numbers are worked out in the
// comments, not by the code under test.
#include "mocapdb/motion_evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "mocapdb/bvh_reader.h"
#include "mocapdb/feature_schema.h"
#include "mocapdb/ground_path.h"

namespace mocapdb {
namespace {

constexpr char kLegs[] = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
  JOINT LeftUpLeg
  {
    OFFSET 10 0 0
    CHANNELS 3 Zrotation Yrotation Xrotation
    JOINT LeftLeg
    {
      OFFSET 0 -40 0
      CHANNELS 3 Zrotation Yrotation Xrotation
      JOINT LeftFoot
      {
        OFFSET 0 -40 0
        CHANNELS 3 Zrotation Yrotation Xrotation
        End Site
        {
          OFFSET 0 0 5
        }
      }
    }
  }
  JOINT RightUpLeg
  {
    OFFSET -10 0 0
    CHANNELS 3 Zrotation Yrotation Xrotation
    JOINT RightLeg
    {
      OFFSET 0 -40 0
      CHANNELS 3 Zrotation Yrotation Xrotation
      JOINT RightFoot
      {
        OFFSET 0 -40 0
        CHANNELS 3 Zrotation Yrotation Xrotation
        End Site
        {
          OFFSET 0 0 5
        }
      }
    }
  }
}
MOTION
)";

// One frame line: root at (x, 80, 0) turned by `hips_y` degrees about Y, the
// right upper leg by `right_x` degrees about X, everything else at rest.
std::string FrameLine(double x, double hips_y, double right_x) {
  std::string line = std::to_string(x) + " 80 0 0 " + std::to_string(hips_y) + " 0";
  line += " 0 0 0  0 0 0  0 0 0";                                // left leg
  line += " 0 0 " + std::to_string(right_x) + "  0 0 0  0 0 0";  // right leg
  return line + "\n";
}

Motion Parse(const std::string& frames, int count) {
  std::string text = kLegs;
  text += "Frames: " + std::to_string(count) + "\nFrame Time: 0.1\n" + frames;
  auto document = ReadBvh(text);
  EXPECT_TRUE(document.ok()) << document.status().ToString();
  return document->motion;
}

TEST(FootSliding, CountsTheSlideOfPlantedFeetOnly) {
  // 11 frames; the right leg is lifted forward (90 degrees about X) in frames
  // 5, 6 and 7, its foot at hip height.
  std::string frames;
  for (int f = 0; f <= 10; ++f) frames += FrameLine(0.5 * f, 0, f >= 5 && f <= 7 ? 90 : 0);
  Motion motion = Parse(frames, 11);
  auto binding = FeatureSchema::Default().Bind(*motion.skeleton, "legs");
  ASSERT_TRUE(binding.ok()) << binding.status().ToString();
  auto report = MeasureFootSliding(motion, *binding, ContactRule{});
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_DOUBLE_EQ(report->leg_length, 80.0);
  EXPECT_NEAR(report->ground, 0.0, 1e-5);  // the hips at 80, the feet 80 below
  ASSERT_EQ(report->feet.size(), 2u);
  // Left foot: on the ground in frames 1..10, each 0.5 units in 0.1 s = 5 units/s,
  // under the 80 units/s limit: 10 frames, 5 units slid.
  EXPECT_EQ(report->feet[0].joint, "LeftFoot");
  EXPECT_EQ(report->feet[0].contact_frames, 10u);
  EXPECT_NEAR(report->feet[0].mean_speed, 5.0, 1e-4);
  EXPECT_NEAR(report->feet[0].max_speed, 5.0, 1e-4);
  EXPECT_NEAR(report->feet[0].distance, 5.0, 1e-5);
  // Right foot: frames 5-7 at height 80 (over the 4-unit limit), frame 8 comes
  // down 80 units in 0.1 s (about 800 units/s, over 80): contact in 1-4 and 9-10.
  EXPECT_EQ(report->feet[1].joint, "RightFoot");
  EXPECT_EQ(report->feet[1].contact_frames, 6u);
  EXPECT_NEAR(report->feet[1].mean_speed, 5.0, 1e-4);
  EXPECT_NEAR(report->feet[1].distance, 3.0, 1e-5);

  // A stricter speed rule (0.05 leg lengths = 4 units/s) sees no contact at all.
  auto strict = MeasureFootSliding(motion, *binding, ContactRule{0.05, 0.05});
  ASSERT_TRUE(strict.ok());
  EXPECT_EQ(strict->feet[0].contact_frames, 0u);
  EXPECT_EQ(strict->feet[0].distance, 0.0);
}

TEST(Transitions, MeasuresTheJumpAgainstTheOrdinarySteps) {
  // 12 frames; the hips turn about Y 2 degrees a frame up to frame 4 (8 deg), then
  // jump to 20 deg at frame 5 (a step of 12 deg), then turn 3 degrees a frame.
  std::string frames;
  for (int f = 0; f < 12; ++f) frames += FrameLine(0, f <= 4 ? 2.0 * f : 20.0 + 3.0 * (f - 5), 0);
  Motion motion = Parse(frames, 12);
  const uint32_t transitions[] = {5, 1, 11};
  TransitionReport report = MeasureTransitions(motion, transitions);
  ASSERT_EQ(report.transitions.size(), 1u);
  const double degree = std::numbers::pi / 180;
  EXPECT_EQ(report.transitions[0].frame, 5u);
  // The step into frame 5: 12 degrees (every other joint still).
  EXPECT_NEAR(report.transitions[0].pose_jump, 12 * degree, 1e-5);
  // The step after (3 deg / 0.1 s) against the step before (2 deg / 0.1 s): 10 deg/s.
  EXPECT_NEAR(report.transitions[0].velocity_jump, 10 * degree, 1e-4);
  // Frame 1 has no step before its previous one; frame 11 no step after it.
  EXPECT_EQ(report.unmeasured, (std::vector<uint32_t>{1, 11}));
  // Other frames 2, 3 (2 deg steps) and 7..10 (3 deg): median 3 deg; no velocity change.
  EXPECT_NEAR(report.median_pose_change, 3 * degree, 1e-5);
  EXPECT_NEAR(report.median_velocity_change, 0.0, 1e-4);
}

TEST(Transitions, FramesNearTwoToThe32AreUnmeasuredNotReadOutsideTheMotion) {
  std::string frames;
  for (int f = 0; f < 12; ++f) frames += FrameLine(0, 2.0 * f, 0);
  Motion motion = Parse(frames, 12);
  const uint32_t transitions[] = {4294967294u, 4294967295u, 12, 5};
  TransitionReport report = MeasureTransitions(motion, transitions);
  ASSERT_EQ(report.transitions.size(), 1u);
  EXPECT_EQ(report.transitions[0].frame, 5u);
  EXPECT_EQ(report.unmeasured, (std::vector<uint32_t>{4294967294u, 4294967295u, 12}));
}

TEST(PathErrorMeasure, IsTheRootsDistanceToThePath) {
  std::string frames;
  for (int f = 0; f <= 10; ++f) frames += FrameLine(0.5 * f, 0, 0);
  Motion motion = Parse(frames, 11);
  // The root walks x = 0 .. 5 at z = 0; the path runs along z = 3 from x = 0 to 8.
  auto path = GroundPath::Parse("0,3 8,3", "test");
  ASSERT_TRUE(path.ok());
  PathError error = MeasurePathError(motion, *path);
  EXPECT_NEAR(error.mean, 3.0, 1e-6);
  EXPECT_NEAR(error.max, 3.0, 1e-6);
  EXPECT_NEAR(error.end, std::hypot(3.0, 3.0), 1e-6);  // (5, 0) to (8, 3)
}

TEST(PathErrorMeasure, IsTakenAtTheMotionsProgressNotAtALaterPass) {
  std::string frames;
  for (int f = 0; f <= 8; ++f) frames += FrameLine(0.5 * f, 0, 0);
  Motion motion = Parse(frames, 9);
  // Out along z = 3 to x = 8, then back along z = 0: the root (x = 0 .. 4 at z = 0) lies on the
  // way back, but has not made the way out, so it is 3 from the path at its progress.
  auto path = GroundPath::Parse("0,3 8,3 8,0 0,0", "test");
  ASSERT_TRUE(path.ok());
  PathError error = MeasurePathError(motion, *path);
  EXPECT_NEAR(error.mean, 3.0, 1e-6);
  EXPECT_NEAR(error.max, 3.0, 1e-6);
  // Walking the path, the progress follows it round the corners: no error.
  std::string walked;
  for (int f = 0; f <= 16; ++f) walked += FrameLine(0.5 * f, 0, 0);
  auto along = GroundPath::Parse("0,0 4,0 4,0.5 4,-0.5 4,0 8,0", "test");
  ASSERT_TRUE(along.ok());
  EXPECT_NEAR(MeasurePathError(Parse(walked, 17), *along).max, 0.0, 1e-9);
}

}  // namespace
}  // namespace mocapdb
