// The bytes of a feature section (spec/features.md section 4.1): a round trip,
// every kind of damage is a Corruption naming the field, and a well-formed
// section that no longer fits the motion or schema is stale (section 4.2).
#include "features/feature_section.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "generated_corpus/synthetic_corpus.h"

namespace mocapdb {
namespace {

class FeatureSection : public ::testing::Test {
 protected:
  void SetUp() override {
    Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 200, 5);
    auto features = ExtractFeatures(FeatureSchema::Default(), motion, "m");
    ASSERT_TRUE(features.ok());
    features_ = std::move(*features);
    bytes_ = EncodeFeatureSection("walk_01", 42, kFingerprint, features_);
    expect_ = {"walk_01", 27, 200, motion.frame_time, 42};
  }
  // Offsets of the parts of section 4.1 for the key "walk_01" (7 bytes, padded to 8).
  static constexpr size_t kValues = 64 + 8 + 16 * 27;
  static constexpr size_t kFlags = kValues + 4 * 200 * 27;
  static constexpr uint64_t kFingerprint = 0x1234567890abcdefull;

  std::string DecodeError(const std::vector<std::byte>& bytes, std::string_view key = "walk_01") {
    auto view = DecodeFeatureSection(bytes, key, "db.mocap: section features/x");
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
  auto view = DecodeFeatureSection(bytes_, "walk_01", "x");
  ASSERT_TRUE(view.ok()) << view.status().ToString();
  EXPECT_EQ(view->version, 2u);
  EXPECT_EQ(view->content_fingerprint, kFingerprint);
  EXPECT_EQ(StaleHeaderReason(*view, expect_), "");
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

TEST_F(FeatureSection, AForeignKeyIsDamage) {
  EXPECT_NE(DecodeError(bytes_, "walk_02")
                .find("offset 64 (feature section of 'walk_02'): holds "
                      "another key"),
            std::string::npos);
  EXPECT_NE(DecodeError(bytes_, "walk_1").find("offset 20"), std::string::npos);
}

TEST_F(FeatureSection, AStaleHeaderNamesTheFieldThatDisagrees) {
  auto view = DecodeFeatureSection(bytes_, "walk_01", "x");
  ASSERT_TRUE(view.ok());
  FeatureSectionExpectation other = expect_;
  other.frame_count = 201;
  EXPECT_EQ(StaleHeaderReason(*view, other), "offset 16: 200 frames, the motion has 201");
  other = expect_;
  other.schema_hash = 43;
  EXPECT_EQ(StaleHeaderReason(*view, other), "offset 32: computed with another schema");
  other = expect_;
  other.frame_time = 0.01;
  EXPECT_EQ(StaleHeaderReason(*view, other), "offset 24: frame time differs from the motion's");
  other = expect_;
  other.dimensions = 26;
  EXPECT_NE(StaleHeaderReason(*view, other).find("offset 12"), std::string::npos);
}

TEST_F(FeatureSection, AVersionOneSectionIsReadButStale) {
  auto old = bytes_;
  const uint32_t one = 1;
  std::memcpy(old.data() + 8, &one, 4);
  EXPECT_NE(DecodeError(old).find("offset 48"), std::string::npos);  // v1 reserved it as 0
  std::memset(old.data() + 48, 0, 8);
  auto view = DecodeFeatureSection(old, "walk_01", "x");
  ASSERT_TRUE(view.ok()) << view.status().ToString();
  EXPECT_EQ(view->version, 1u);
  EXPECT_EQ(view->complete_count, features_.complete_count);
  EXPECT_NE(StaleHeaderReason(*view, expect_).find("version 1 has no content fingerprint"),
            std::string::npos);
  const uint32_t three = 3;
  std::memcpy(old.data() + 8, &three, 4);
  EXPECT_NE(DecodeError(old).find("version 3, expected 1 or 2"), std::string::npos);
}

TEST_F(FeatureSection, DamageIsAnErrorNeverASkippedFrame) {
  auto damaged = bytes_;
  damaged[0] = std::byte{'X'};
  EXPECT_NE(DecodeError(damaged).find("bad magic"), std::string::npos);

  damaged = bytes_;
  damaged.pop_back();
  EXPECT_NE(DecodeError(damaged).find("length"), std::string::npos);

  damaged = bytes_;
  damaged[kFlags + 3] = std::byte{2};
  EXPECT_NE(DecodeError(damaged).find("frame 3 has flag 2"), std::string::npos);

  damaged = bytes_;
  float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(damaged.data() + kValues + 4 * (10 * 27 + 4), &nan, 4);
  EXPECT_NE(DecodeError(damaged).find(
                "offset " + std::to_string(kValues + 4 * (10 * 27 + 4)) +
                " (feature section of 'walk_01'): frame 10 dimension 4 is not finite"),
            std::string::npos);

  damaged = bytes_;  // an incomplete frame that claims a value: padding in disguise
  float zero = 0;
  std::memcpy(damaged.data() + kValues + 4 * (190 * 27), &zero, 4);
  EXPECT_NE(DecodeError(damaged).find("frame 190 dimension 0 is not NaN"), std::string::npos);

  damaged = bytes_;  // a complete frame marked incomplete breaks the count
  damaged[kFlags + 5] = std::byte{0};
  for (int d = 0; d < 27; ++d) std::memcpy(damaged.data() + kValues + 4 * (5 * 27 + d), &nan, 4);
  EXPECT_NE(DecodeError(damaged).find("disagrees with the flags"), std::string::npos);
}

}  // namespace
}  // namespace mocapdb
