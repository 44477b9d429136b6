// DTW: the fast computer against the textbook reference, bands, abandoning.
#include "mocapdb/dtw.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/frame_distance.h"
#include "tests/select/random_quat_support.h"

namespace mocapdb {
namespace {

using testing::RandomWindow;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<float> RandomWeights(synth::SplitMix64& rng, uint32_t joints) {
  std::vector<float> weights(joints);
  for (float& w : weights) w = rng.Chance(0.2) ? 1.0f : static_cast<float>(rng.Uniform(0, 3));
  return weights;
}

void ExpectRelativelyEqual(double actual, double expected, const char* what) {
  if (std::isinf(expected)) {
    EXPECT_TRUE(std::isinf(actual)) << what << ": " << actual;
    return;
  }
  EXPECT_NEAR(actual, expected, expected * 1e-5 + 1e-12) << what;
}

TEST(Dtw, EqualsTheReferenceOnRandomWindowsWithAndWithoutBands) {
  synth::SplitMix64 rng(2024);
  DtwComputer dtw;
  MotionWindow query, candidate;
  for (int trial = 0; trial < 400; ++trial) {
    uint32_t n = 1 + rng.Below(12), m = 1 + rng.Below(12), joints = 1 + rng.Below(40);
    bool smooth = rng.Chance(0.5);
    RandomWindow(rng, n, joints, smooth, &query);
    RandomWindow(rng, m, joints, smooth, &candidate);
    std::vector<float> weights = RandomWeights(rng, joints);
    DtwOptions options;
    if (rng.Chance(0.5)) options.band_radius = rng.Below(5);
    double reference = ReferenceDtw(query, candidate, weights, options);
    DtwResult fast = dtw.Run(query, candidate, weights, options);
    EXPECT_FALSE(fast.abandoned);
    ExpectRelativelyEqual(fast.distance, reference, "no abandoning");
  }
}

// The chordal joint distance through the same seam: the vectorised kernel
// equals the double reference, abandoning included, and the reference is
// 2 sin(theta / 4) of the geodesic angle.
TEST(Dtw, TheChordalJointDistanceEqualsItsReference) {
  synth::SplitMix64 rng(77);
  DtwComputer dtw;
  MotionWindow query, candidate;
  DtwOptions chord;
  chord.joint_distance = JointDistance::kQuaternionChord;
  for (int trial = 0; trial < 300; ++trial) {
    uint32_t n = 1 + rng.Below(12), m = 1 + rng.Below(12), joints = 1 + rng.Below(40);
    RandomWindow(rng, n, joints, rng.Chance(0.5), &query);
    RandomWindow(rng, m, joints, rng.Chance(0.5), &candidate);
    std::vector<float> weights = RandomWeights(rng, joints);
    const double reference = ReferenceDtw(query, candidate, weights, chord);
    ExpectRelativelyEqual(dtw.Run(query, candidate, weights, chord).distance, reference, "chord");
    // A different metric gives a different distance (the seam is not ignored).
    if (reference > 1e-3) {
      EXPECT_NE(dtw.Run(query, candidate, weights).distance, reference);
    }
    const DtwResult cut = dtw.Run(query, candidate, weights, chord, reference * 0.5);
    if (cut.abandoned) {
      EXPECT_GT(cut.distance, reference * 0.5);
    } else {
      ExpectRelativelyEqual(cut.distance, reference, "chord, not abandoned");
    }
  }
  for (int trial = 0; trial < 200; ++trial) {
    const Quat a = testing::RandomUnitQuat(rng), b = testing::RandomUnitQuat(rng);
    const double theta = ReferenceGeodesicAngle(a, b);
    EXPECT_NEAR(ReferenceJointDistance(JointDistance::kQuaternionChord, a, b),
                2.0 * std::sin(theta / 4.0), 1e-6);
    EXPECT_EQ(ReferenceJointDistance(JointDistance::kGeodesicAngle, a, b), theta);
  }
}

TEST(Dtw, AbandonsOnlyWhenTheTrueDistanceIsAboveTheThreshold) {
  synth::SplitMix64 rng(99);
  DtwComputer dtw;
  MotionWindow query, candidate;
  int abandoned = 0, kept = 0;
  for (int trial = 0; trial < 600; ++trial) {
    uint32_t n = 1 + rng.Below(12), m = 1 + rng.Below(12), joints = 1 + rng.Below(40);
    RandomWindow(rng, n, joints, rng.Chance(0.7), &query);
    RandomWindow(rng, m, joints, true, &candidate);
    std::vector<float> weights = RandomWeights(rng, joints);
    DtwOptions options;
    if (rng.Chance(0.5)) options.band_radius = 1 + rng.Below(4);
    double reference = ReferenceDtw(query, candidate, weights, options);
    if (std::isinf(reference)) continue;
    double threshold = reference * rng.Uniform(0.2, 1.8);
    DtwResult fast = dtw.Run(query, candidate, weights, options, threshold);
    if (fast.abandoned) {
      ++abandoned;
      EXPECT_GT(reference, threshold * (1 - 1e-5)) << "abandoned a candidate under the threshold";
      EXPECT_GT(fast.distance, threshold);
      EXPECT_LE(fast.distance, reference * (1 + 1e-5)) << "the bound must not exceed the distance";
    } else {
      ++kept;
      ExpectRelativelyEqual(fast.distance, reference, "not abandoned");
    }
  }
  EXPECT_GT(abandoned, 50) << "the test must exercise abandoning";
  EXPECT_GT(kept, 50);
}

TEST(Dtw, EqualsTheReferenceOnGeneratedMotion) {
  auto skeleton = synth::CmuLikeSkeleton();
  FrameMetric metric = FrameMetric::AllJoints(31);
  Motion a = synth::GenerateMotion(skeleton, 300, 1);
  Motion b = synth::GenerateMotion(skeleton, 300, 2);
  DtwComputer dtw;
  MotionWindow query, candidate;
  query.Fill(a, FrameRange{290, 300}, metric);
  for (uint32_t start = 0; start < 290; start += 17) {
    candidate.Fill(b, FrameRange{start, start + 10}, metric);
    double reference = ReferenceDtw(query, candidate, metric.weights());
    ExpectRelativelyEqual(dtw.Run(query, candidate, metric.weights()).distance, reference,
                          "generated");
  }
}

TEST(Dtw, IdenticalWindowsAreAtDistanceZero) {
  Motion a = synth::GenerateMotion(synth::CmuLikeSkeleton(), 40, 5);
  FrameMetric metric = FrameMetric::AllJoints(31);
  MotionWindow query, candidate;
  query.Fill(a, FrameRange{10, 20}, metric);
  candidate.Fill(a, FrameRange{10, 20}, metric);
  DtwComputer dtw;
  EXPECT_EQ(dtw.Run(query, candidate, metric.weights()).distance, 0.0);
  EXPECT_LT(ReferenceDtw(query, candidate, metric.weights()), 1e-12);
}

TEST(Dtw, OneQueryFrameSumsTheCandidateRow) {
  synth::SplitMix64 rng(3);
  MotionWindow query, candidate;
  RandomWindow(rng, 1, 5, false, &query);
  RandomWindow(rng, 4, 5, false, &candidate);
  std::vector<float> weights(5, 1.0f);
  FrameMetric metric = FrameMetric::AllJoints(5);
  double sum = 0.0;
  for (uint32_t k = 0; k < 4; ++k) {
    std::vector<Quat> a, b;
    for (uint32_t j = 0; j < 5; ++j) {
      a.push_back(query.Get(j, 0));
      b.push_back(candidate.Get(j, k));
    }
    sum += ReferenceFrameDistance(metric, a, b);
  }
  DtwComputer dtw;
  EXPECT_NEAR(dtw.Run(query, candidate, weights).distance, sum, sum * 1e-6);
}

TEST(Dtw, ABandThatLeavesNoPathGivesInfinity) {
  synth::SplitMix64 rng(4);
  MotionWindow query, candidate;
  RandomWindow(rng, 2, 3, true, &query);
  RandomWindow(rng, 5, 3, true, &candidate);
  std::vector<float> weights(3, 1.0f);
  DtwOptions zero_band;
  zero_band.band_radius = 0;
  DtwComputer dtw;
  EXPECT_TRUE(std::isinf(ReferenceDtw(query, candidate, weights, zero_band)));
  DtwResult fast = dtw.Run(query, candidate, weights, zero_band);
  EXPECT_TRUE(std::isinf(fast.distance));
  EXPECT_FALSE(fast.abandoned);
}

TEST(Dtw, ABandOfZeroOnEqualLengthsIsTheDiagonal) {
  synth::SplitMix64 rng(6);
  MotionWindow query, candidate;
  RandomWindow(rng, 6, 4, true, &query);
  RandomWindow(rng, 6, 4, true, &candidate);
  std::vector<float> weights(4, 1.0f);
  FrameMetric metric = FrameMetric::AllJoints(4);
  double diagonal = 0.0;
  for (uint32_t i = 0; i < 6; ++i) {
    std::vector<Quat> a, b;
    for (uint32_t j = 0; j < 4; ++j) {
      a.push_back(query.Get(j, i));
      b.push_back(candidate.Get(j, i));
    }
    diagonal += ReferenceFrameDistance(metric, a, b);
  }
  DtwOptions band;
  band.band_radius = 0;
  DtwComputer dtw;
  EXPECT_NEAR(dtw.Run(query, candidate, weights, band).distance, diagonal, diagonal * 1e-5);
  EXPECT_LE(dtw.Run(query, candidate, weights).distance, diagonal * (1 + 1e-6));
}

TEST(Dtw, LowerBoundAloneAbandonsAHopelessCandidate) {
  synth::SplitMix64 rng(8);
  MotionWindow query, candidate;
  RandomWindow(rng, 10, 31, false, &query);
  RandomWindow(rng, 10, 31, false, &candidate);
  std::vector<float> weights(31, 1.0f);
  DtwComputer dtw;
  DtwResult result = dtw.Run(query, candidate, weights, {}, 1e-3);
  EXPECT_TRUE(result.abandoned);
  EXPECT_GT(result.distance, 1e-3);
}

TEST(Dtw, EmptyWindowsAreInfinitelyFar) {
  MotionWindow empty, one;
  empty.Reset(0, 2);
  one.Reset(1, 2);
  std::vector<float> weights(2, 1.0f);
  DtwComputer dtw;
  EXPECT_TRUE(std::isinf(dtw.Run(empty, one, weights).distance));
  EXPECT_TRUE(std::isinf(dtw.Run(one, empty, weights).distance));
  EXPECT_TRUE(std::isinf(ReferenceDtw(empty, one, weights)));
}

TEST(Dtw, NonFiniteDataNeverLooksClose) {
  MotionWindow query, candidate;
  query.Reset(3, 1);
  candidate.Reset(3, 1);
  candidate.Set(0, 1, Quat{std::nanf(""), 0, 0, 0});
  std::vector<float> weights(1, 1.0f);
  DtwComputer dtw;
  DtwResult result = dtw.Run(query, candidate, weights);
  EXPECT_FALSE(result.distance < 1.0) << result.distance;
}

}  // namespace
}  // namespace mocapdb
