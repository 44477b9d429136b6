// The synthesis loop and its splice: continuity of root motion, heading and
// rotations at every join.
#include "mocapdb/synthesis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "generated_corpus/synthetic_corpus.h"
#include "synthesis/continuation.h"
#include "tests/support/memory_store_support.h"

namespace mocapdb {
namespace {

// prefix + number (std::string's operator+ trips GCC 12's -Wrestrict at -O3).
std::string KeyOf(const char* prefix, int number) {
  std::string key = prefix;
  key += std::to_string(number);
  return key;
}

using testing::InMemoryMotionStore;
using testing::VectorCandidateSource;

double Distance(Vec3 a, Vec3 b) { return std::hypot(a.x - b.x, a.y - b.y, a.z - b.z); }

// The largest root step between consecutive frames of a motion.
double LargestStep(const Motion& motion) {
  double largest = 0.0;
  for (uint32_t f = 1; f < motion.frame_count; ++f) {
    largest = std::max(largest, Distance(motion.RootPosition(f), motion.RootPosition(f - 1)));
  }
  return largest;
}

double AngleDifference(double a, double b) {
  double d = std::fmod(std::fabs(a - b), 2 * std::numbers::pi);
  return std::min(d, 2 * std::numbers::pi - d);
}

TEST(Continuation, SlerpFromIdentityScalesTheAngle) {
  Quat q = Canonical(Normalized(Quat{0.8f, 0.3f, -0.4f, 0.2f}));
  EXPECT_LT(GeodesicAngle(SlerpFromIdentity(q, 1.0), q), 1e-5f);
  EXPECT_LT(GeodesicAngle(SlerpFromIdentity(q, 0.0), Quat::Identity()), 1e-6f);
  float whole = GeodesicAngle(q, Quat::Identity());
  EXPECT_NEAR(GeodesicAngle(SlerpFromIdentity(q, 0.25), Quat::Identity()), whole / 4, 1e-5f);
  Quat minus{-q.w, -q.x, -q.y, -q.z};
  EXPECT_LT(GeodesicAngle(SlerpFromIdentity(minus, 0.5), SlerpFromIdentity(q, 0.5)), 1e-5f);
}

TEST(Continuation, HeadingOfATurnAboutYIsItsAngle) {
  for (double angle : {-3.0, -1.0, 0.0, 0.5, 2.5}) {
    EXPECT_NEAR(Heading(RotationAboutY(angle)), angle, 1e-6);
  }
}

TEST(Continuation, CarriesTheRootOnAndBlendsTheJoin) {
  auto skeleton = synth::CmuLikeSkeleton();
  Motion output = synth::GenerateMotion(skeleton, 200, 11);
  Motion chunk = synth::GenerateMotion(skeleton, 150, 12);
  const uint32_t last = output.frame_count - 1;
  const Vec3 end_position = output.RootPosition(last);
  const double end_heading = Heading(output.rotation(last, 0));
  const double steps = std::max(LargestStep(output), LargestStep(chunk));

  AppendContinuation(chunk, 8, &output);
  ASSERT_EQ(output.frame_count, 350u);
  ASSERT_EQ(output.rotations.size(), 350u * 31u);
  EXPECT_LE(Distance(output.RootPosition(last + 1), end_position), 1.5 * steps);
  EXPECT_LT(AngleDifference(Heading(output.rotation(last + 1, 0)), end_heading), 0.1);
  for (uint32_t j = 1; j < 31; ++j) {
    float raw_jump = GeodesicAngle(output.rotation(last, j), chunk.rotation(0, j));
    float join = GeodesicAngle(output.rotation(last, j), output.rotation(last + 1, j));
    EXPECT_LE(join, raw_jump / 8 + 0.02f) << "joint " << j;
  }
  // After the crossfade the chunk's own joint rotations are untouched.
  for (uint32_t f = 8; f < 150; ++f) {
    for (uint32_t j = 1; j < 31; ++j) {
      EXPECT_LT(GeodesicAngle(output.rotation(last + 1 + f, j), chunk.rotation(f, j)), 1e-5f);
    }
  }
  // The root path keeps its shape: distances between chunk frames are kept.
  EXPECT_NEAR(Distance(output.RootPosition(349), output.RootPosition(300)),
              Distance(chunk.RootPosition(149), chunk.RootPosition(100)), 1e-3);
}

TEST(Synthesis, ChainsOneChunkPerQueryWithContinuousRootMotion) {
  auto skeleton = synth::CmuLikeSkeleton();
  InMemoryMotionStore store;
  store.Add("start", synth::GenerateMotion(skeleton, 120, 1));
  for (int i = 0; i < 4; ++i) {
    store.Add(KeyOf("clip", i), synth::GenerateMotion(skeleton, 300, 100 + i));
  }
  auto sources = [](size_t step) -> Result<std::unique_ptr<CandidateSource>> {
    std::vector<VectorCandidateSource::Item> items;
    for (int i = 0; i < 4; ++i) {
      uint32_t start = static_cast<uint32_t>(20 * step + 30 * i);
      items.push_back({KeyOf("clip", i), start, start + 90});
    }
    return std::unique_ptr<CandidateSource>(new VectorCandidateSource(std::move(items)));
  };
  SynthesisOptions options;
  options.select.mode = SelectMode::kBest;
  auto result = Synthesize(&store, "start", 3, sources, options);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  ASSERT_EQ(result->steps.size(), 3u);
  EXPECT_EQ(result->motion.frame_count, 120u + 3 * 90u);
  EXPECT_EQ(result->motion.skeleton, skeleton);
  double steps = LargestStep(store.motion("start"));
  for (int i = 0; i < 4; ++i) steps = std::max(steps, LargestStep(store.motion(KeyOf("clip", i))));
  for (const SynthesisStep& step : result->steps) {
    EXPECT_EQ(step.output.size(), 90u);
    EXPECT_EQ(step.iterations, 4u);
    EXPECT_FALSE(step.fell_back);
    uint32_t join = step.output.begin;
    EXPECT_LE(Distance(result->motion.RootPosition(join), result->motion.RootPosition(join - 1)),
              1.5 * steps)
        << "a jump at frame " << join;
  }
}

TEST(Synthesis, FallsBackToTheNearestWhenNothingIsUnderTheThreshold) {
  auto skeleton = synth::CmuLikeSkeleton();
  InMemoryMotionStore store;
  store.Add("start", synth::GenerateMotion(skeleton, 60, 1));
  store.Add("clip", synth::GenerateMotion(skeleton, 60, 2));
  auto sources = [](size_t) -> Result<std::unique_ptr<CandidateSource>> {
    return std::unique_ptr<CandidateSource>(
        new VectorCandidateSource({{"clip", 0, 30}, {"clip", 10, 40}}));
  };
  SynthesisOptions options;
  options.select.threshold = 1e-6;
  auto result = Synthesize(&store, "start", 1, sources, options);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_TRUE(result->steps[0].fell_back);
  EXPECT_FALSE(result->steps[0].choice.under_threshold);
  options.fall_back_to_best = false;
  EXPECT_TRUE(Synthesize(&store, "start", 1, sources, options).status().IsNotFound());
}

TEST(Synthesis, UnknownStartIsNotFound) {
  InMemoryMotionStore store;
  auto sources = [](size_t) -> Result<std::unique_ptr<CandidateSource>> {
    return std::unique_ptr<CandidateSource>(new VectorCandidateSource({}));
  };
  EXPECT_TRUE(Synthesize(&store, "nope", 1, sources, {}).status().IsNotFound());
}

}  // namespace
}  // namespace mocapdb
