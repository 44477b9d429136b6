// The bytes of a feature section (spec/features.md section 4.1): a round trip,
// and every kind of damage or staleness is a Corruption naming the field.
#include "select/feature_section.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "tools/synth/synthetic_corpus.h"

namespace mocapdb {
namespace {

class FeatureSection : public ::testing::Test {
 protected:
  void SetUp() override {
    Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 200, 5);
    auto features = ExtractFeatures(FeatureSchema::Default(), motion, "m");
    ASSERT_TRUE(features.ok());
    features_ = std::move(*features);
    bytes_ = EncodeFeatureSection("walk_01", 42, features_);
    expect_ = {"walk_01", 27, 200, motion.frame_time, 42};
  }
  // Offsets of the parts of section 4.1 for the key "walk_01" (7 bytes, padded to 8).
  static constexpr size_t kValues = 64 + 8 + 16 * 27;
  static constexpr size_t kFlags = kValues + 4 * 200 * 27;

  std::string DecodeError(const std::vector<std::byte>& bytes,
                          const FeatureSectionExpectation& expect) {
    auto view = DecodeFeatureSection(bytes, expect, "db.mocap: section features/x");
    EXPECT_FALSE(view.ok());
    if (view.ok()) return "";
    EXPECT_TRUE(view.status().IsCorruption());
    return std::string(view.status().message());
  }

  MotionFeatures features_;
  std::vector<std::byte> bytes_;
  FeatureSectionExpectation expect_;
};

TEST_F(FeatureSection, RoundTripsTheFeaturesAndTheirStatistics) {
  ASSERT_EQ(bytes_.size(), kFlags + 200);
  auto view = DecodeFeatureSection(bytes_, expect_, "x");
  ASSERT_TRUE(view.ok()) << view.status().ToString();
  EXPECT_EQ(view->complete_count, features_.complete_count);
  EXPECT_EQ(view->first_complete, 0u);
  EXPECT_EQ(0,
            std::memcmp(view->values.data(), features_.values.data(), features_.values.size() * 4));
  EXPECT_EQ(view->stats[5].mean, features_.stats[5].mean);
  EXPECT_EQ(view->flags[199], 0);
  EXPECT_EQ(FeatureSectionName("walk_01").size(), 9u + 16u);
  EXPECT_EQ(FeatureSectionName("walk_01").substr(0, 9), "features/");
  EXPECT_NE(FeatureSectionName("walk_01"), FeatureSectionName("walk_02"));
}

TEST_F(FeatureSection, StaleOrForeignSectionsAreRefusedNamingTheField) {
  FeatureSectionExpectation other = expect_;
  other.frame_count = 201;
  EXPECT_NE(DecodeError(bytes_, other)
                .find("offset 16 (feature section of 'walk_01'): 200 frames, "
                      "the motion has 201 (stale features"),
            std::string::npos);
  other = expect_;
  other.schema_hash = 43;
  EXPECT_NE(DecodeError(bytes_, other).find("offset 32"), std::string::npos);
  other = expect_;
  other.key = "walk_02";
  EXPECT_NE(DecodeError(bytes_, other)
                .find("offset 64 (feature section of 'walk_02'): holds "
                      "another key"),
            std::string::npos);
  other = expect_;
  other.frame_time = 0.01;
  EXPECT_NE(DecodeError(bytes_, other).find("offset 24"), std::string::npos);
}

TEST_F(FeatureSection, DamageIsAnErrorNeverASkippedFrame) {
  auto damaged = bytes_;
  damaged[0] = std::byte{'X'};
  EXPECT_NE(DecodeError(damaged, expect_).find("bad magic"), std::string::npos);

  damaged = bytes_;
  damaged.pop_back();
  EXPECT_NE(DecodeError(damaged, expect_).find("length"), std::string::npos);

  damaged = bytes_;
  damaged[kFlags + 3] = std::byte{2};
  EXPECT_NE(DecodeError(damaged, expect_).find("frame 3 has flag 2"), std::string::npos);

  damaged = bytes_;
  float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(damaged.data() + kValues + 4 * (10 * 27 + 4), &nan, 4);
  EXPECT_NE(DecodeError(damaged, expect_)
                .find("offset " + std::to_string(kValues + 4 * (10 * 27 + 4)) +
                      " (feature section of 'walk_01'): frame 10 dimension 4 is not finite"),
            std::string::npos);

  damaged = bytes_;  // an incomplete frame that claims a value: padding in disguise
  float zero = 0;
  std::memcpy(damaged.data() + kValues + 4 * (190 * 27), &zero, 4);
  EXPECT_NE(DecodeError(damaged, expect_).find("frame 190 dimension 0 is not NaN"),
            std::string::npos);

  damaged = bytes_;  // a complete frame marked incomplete breaks the count
  damaged[kFlags + 5] = std::byte{0};
  for (int d = 0; d < 27; ++d) std::memcpy(damaged.data() + kValues + 4 * (5 * 27 + d), &nan, 4);
  EXPECT_NE(DecodeError(damaged, expect_).find("disagrees with the flags"), std::string::npos);
}

}  // namespace
}  // namespace mocapdb
