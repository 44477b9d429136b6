// Feature extraction: the values are the forward kinematics of format/kinematics
// expressed in the root's ground frame; the future samples near a motion's end
// are marked incomplete (NaN), never padded; the features do not change when
// the whole motion is turned about the vertical and moved on the ground.
#include "mocapdb/feature_extractor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "generated_corpus/synthetic_corpus.h"
#include "motion/kinematics.h"

namespace mocapdb {
namespace {

Motion Walk(uint32_t frames = 600, uint64_t seed = 7) {
  return synth::GenerateMotion(synth::CmuLikeSkeleton(), frames, seed);
}

TEST(FeatureExtractor, FramesWithoutTheirFutureSamplesAreIncompleteAndNaN) {
  Motion motion = Walk(600);  // 120 fps: the last sample is 120 frames ahead
  auto features = ExtractFeatures(FeatureSchema::Default(), motion, "walk");
  ASSERT_TRUE(features.ok()) << features.status().ToString();
  EXPECT_EQ(features->dimensions, 27u);
  EXPECT_EQ(features->first_complete, 0u);
  EXPECT_EQ(features->complete_count, 480u);
  for (uint32_t f = 0; f < 600; ++f) {
    EXPECT_EQ(features->flags[f], f < 480 ? 1 : 0) << f;
    for (float v : features->frame(f)) {
      if (f < 480) {
        ASSERT_TRUE(std::isfinite(v)) << f;
      } else {
        ASSERT_TRUE(std::isnan(v)) << f;
      }
    }
  }
  auto past = FeatureSchema::Parse("feature p trajectory hips -0.5 1\n", "past");
  ASSERT_TRUE(past.ok());
  auto with_past = ExtractFeatures(*past, motion, "walk");
  ASSERT_TRUE(with_past.ok());
  EXPECT_EQ(with_past->first_complete, 60u);
  EXPECT_EQ(with_past->complete_count, 540u);
}

TEST(FeatureExtractor, ValuesAreTheKinematicsInTheRootGroundFrame) {
  Motion motion = Walk(300);
  const Skeleton& skeleton = *motion.skeleton;
  FeatureSchema schema = FeatureSchema::Default();
  auto features = ExtractFeatures(schema, motion, "walk");
  ASSERT_TRUE(features.ok()) << features.status().ToString();
  const uint32_t hips = 0;
  const uint32_t left_foot = skeleton.FindJoint("LeftFoot");
  const uint32_t left_upleg = skeleton.FindJoint("LeftUpLeg");
  const uint32_t right_upleg = skeleton.FindJoint("RightUpLeg");
  std::vector<Vec3> positions(skeleton.joint_count()), previous(skeleton.joint_count()),
      future(skeleton.joint_count());
  std::vector<Quat> rotations(skeleton.joint_count());
  for (uint32_t f : {1u, 57u, 130u, 179u}) {
    GlobalPose(motion, f, positions, rotations);
    GlobalPose(motion, f - 1, previous, rotations);
    GlobalPose(motion, f + 40, future, rotations);  // 0.333333 s at 120 fps
    auto facing = [&](const std::vector<Vec3>& p) {
      double ax = p[left_upleg].x - p[right_upleg].x, az = p[left_upleg].z - p[right_upleg].z;
      double n = std::hypot(az, ax);
      return std::pair<double, double>{-az / n, ax / n};
    };
    auto [fx, fz] = facing(positions);
    auto local = [&](const Vec3& p, bool point) {
      double x = p.x - (point ? positions[hips].x : 0), z = p.z - (point ? positions[hips].z : 0);
      return std::pair<double, double>{x * fz - z * fx, x * fx + z * fz};
    };
    std::span<const float> row = features->frame(f);
    auto [lx, lz] = local(positions[left_foot], true);
    EXPECT_NEAR(row[0], lx, 1e-3);
    EXPECT_NEAR(row[1], positions[left_foot].y, 1e-3);
    EXPECT_NEAR(row[2], lz, 1e-3);
    const double fps = 1.0 / motion.frame_time;
    Vec3 v{static_cast<float>((positions[left_foot].x - previous[left_foot].x) * fps),
           static_cast<float>((positions[left_foot].y - previous[left_foot].y) * fps),
           static_cast<float>((positions[left_foot].z - previous[left_foot].z) * fps)};
    auto [vx, vz] = local(v, false);
    EXPECT_NEAR(row[6], vx, 0.05);
    EXPECT_NEAR(row[7], v.y, 0.05);
    EXPECT_NEAR(row[8], vz, 0.05);
    auto [tx, tz] = local(future[hips], true);
    EXPECT_NEAR(row[15], tx, 1e-3);
    EXPECT_NEAR(row[16], tz, 1e-3);
    auto [gx, gz] = facing(future);
    auto [dx, dz] = local(Vec3{static_cast<float>(gx), 0, static_cast<float>(gz)}, false);
    EXPECT_NEAR(row[21], dx, 1e-4);
    EXPECT_NEAR(row[22], dz, 1e-4);
  }
}

TEST(FeatureExtractor, TurningAndMovingTheWholeMotionOnTheGroundChangesNothing) {
  Motion motion = Walk(400, 11);
  Motion moved = motion;
  const float angle = 1.1f;
  const Quat turn{std::cos(angle / 2), 0, std::sin(angle / 2), 0};
  for (uint32_t f = 0; f < moved.frame_count; ++f) {
    Quat& root = moved.rotations[size_t{f} * moved.joint_count()];
    root = Canonical(Multiply(turn, root));
    Vec3& t = moved.translations[size_t{f} * moved.translated_count()];
    Vec3 r = Rotate(turn, t);
    t = Vec3{r.x + 250.0f, r.y, r.z - 90.0f};
  }
  auto a = ExtractFeatures(FeatureSchema::Default(), motion, "a");
  auto b = ExtractFeatures(FeatureSchema::Default(), moved, "b");
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->complete_count, b->complete_count);
  for (size_t i = 0; i < size_t{a->complete_count} * a->dimensions; ++i) {
    ASSERT_NEAR(a->values[i], b->values[i], 2e-2) << i;
  }
}

TEST(FeatureExtractor, StatisticsAreWelfordOverTheCompleteFrames) {
  Motion motion = Walk(500, 3);
  auto features = ExtractFeatures(FeatureSchema::Default(), motion, "walk");
  ASSERT_TRUE(features.ok());
  for (uint32_t d = 0; d < features->dimensions; ++d) {
    double sum = 0;
    for (uint32_t f = 0; f < features->complete_count; ++f) sum += features->frame(f)[d];
    double mean = sum / features->complete_count;
    double m2 = 0;
    for (uint32_t f = 0; f < features->complete_count; ++f) {
      m2 += (features->frame(f)[d] - mean) * (features->frame(f)[d] - mean);
    }
    EXPECT_NEAR(features->stats[d].mean, mean, 1e-9 * (1 + std::abs(mean)));
    EXPECT_NEAR(features->stats[d].m2, m2, 1e-7 * (1 + m2));
  }
}

TEST(FeatureExtractor, AMotionWithoutAPositiveFrameTimeIsAnError) {
  Motion motion = Walk(50);
  motion.frame_time = 0;
  auto features = ExtractFeatures(FeatureSchema::Default(), motion, "still");
  ASSERT_FALSE(features.ok());
  EXPECT_NE(features.status().message().find("still: frame time 0"), std::string_view::npos)
      << features.status().message();
}

}  // namespace
}  // namespace mocapdb
