// The frame distance: the geodesic angle formula and the joint metric.
#include "mocapdb/frame_distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "tests/select/random_quat_support.h"

namespace mocapdb {
namespace {

using testing::AxisAngle;
using testing::RandomUnitQuat;

TEST(FrameDistance, AngleOfAKnownRotationIsItsAngleDownToMicroradians) {
  for (double angle : {1e-6, 1e-5, 1e-3, 0.1, 1.0, 2.0, 3.0, 3.14}) {
    Quat a = AxisAngle(0.3, -0.5, 0.8, 0.4);
    Quat b = Multiply(a, AxisAngle(1.0, 2.0, -0.5, angle));
    FrameMetric metric = FrameMetric::AllJoints(1);
    std::vector<Quat> pa{a}, pb{b};
    EXPECT_NEAR(FrameDistance(metric, pa, pb), angle, angle * 2e-5 + 1e-7) << angle;
    EXPECT_NEAR(ReferenceFrameDistance(metric, pa, pb), angle, angle * 2e-5 + 1e-7) << angle;
  }
}

TEST(FrameDistance, QAndMinusQAreTheSameRotation) {
  Quat q = AxisAngle(0.1, 0.9, 0.2, 1.3);
  Quat minus{-q.w, -q.x, -q.y, -q.z};
  std::vector<Quat> a{q}, b{minus};
  EXPECT_LT(FrameDistance(FrameMetric::AllJoints(1), a, b), 1e-6);
  EXPECT_LT(ReferenceGeodesicAngle(q, minus), 1e-6);
}

TEST(FrameDistance, MatchesTheDoubleReferenceOnRandomPoses) {
  synth::SplitMix64 rng(17);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Quat> a, b;
    for (int j = 0; j < 38; ++j) {
      a.push_back(RandomUnitQuat(rng));
      b.push_back(RandomUnitQuat(rng));
    }
    FrameMetric metric = FrameMetric::AllJoints(38);
    double reference = ReferenceFrameDistance(metric, a, b);
    EXPECT_NEAR(FrameDistance(metric, a, b), reference, reference * 1e-6);
  }
}

TEST(FrameDistance, SubsetCountsOnlyTheChosenJointsWithTheirWeights) {
  std::vector<Quat> a(4, Quat::Identity());
  std::vector<Quat> b = {AxisAngle(1, 0, 0, 0.1), AxisAngle(0, 1, 0, 0.2), AxisAngle(0, 0, 1, 0.3),
                         AxisAngle(1, 1, 0, 0.4)};
  std::vector<JointWeight> joints = {{3, 2.0f}, {1, 0.5f}};
  auto metric = FrameMetric::Subset(joints, 4);
  ASSERT_TRUE(metric.ok()) << metric.status().ToString();
  EXPECT_EQ(metric->min_joint_count(), 4u);
  EXPECT_NEAR(FrameDistance(*metric, a, b), 2.0 * 0.4 + 0.5 * 0.2, 1e-6);
  EXPECT_NEAR(ReferenceFrameDistance(*metric, a, b), 2.0 * 0.4 + 0.5 * 0.2, 1e-6);
}

TEST(FrameMetric, RejectsBadSubsets) {
  std::vector<JointWeight> outside = {{4, 1.0f}};
  std::vector<JointWeight> twice = {{1, 1.0f}, {1, 2.0f}};
  std::vector<JointWeight> negative = {{0, -1.0f}};
  std::vector<JointWeight> not_finite = {{0, std::nanf("")}};
  EXPECT_TRUE(FrameMetric::Subset({}, 4).status().IsInvalidArgument());
  EXPECT_TRUE(FrameMetric::Subset(outside, 4).status().IsInvalidArgument());
  EXPECT_TRUE(FrameMetric::Subset(twice, 4).status().IsInvalidArgument());
  EXPECT_TRUE(FrameMetric::Subset(negative, 4).status().IsInvalidArgument());
  EXPECT_TRUE(FrameMetric::Subset(not_finite, 4).status().IsInvalidArgument());
}

}  // namespace
}  // namespace mocapdb
