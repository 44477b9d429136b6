// A match's cost explained (spec/features.md section 6.2): the parts per
// feature and the continuation bias sum to the cost the search reports, with
// and without a bias, for a schema of weighted features.
#include "mocapdb/pose_cost.h"

#include <gtest/gtest.h>

#include <cmath>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/database.h"
#include "mocapdb/feature_store.h"
#include "mocapdb/pose_index.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::TempDir;

TEST(PoseCost, ThePartsSumToTheCostOfEveryMatch) {
  auto schema = FeatureSchema::Parse(
      "feature feet position left_foot 0 2.5\nfeature hips_v velocity hips 0 0.5\n"
      "feature future trajectory hips 0.5 1\nfeature facing direction - 0.5 3\n",
      "weighted.schema");
  ASSERT_TRUE(schema.ok()) << schema.status().ToString();
  TempDir dir;
  const std::string path = (dir / "cost.mocap").string();
  {
    auto db = Database::Open(path, {.read_only = false, .create_if_missing = true});
    ASSERT_TRUE(db.ok()) << db.status().ToString();
    ASSERT_TRUE(StageFeatureSchema(db->get(), *schema).ok());
    for (int i = 0; i < 3; ++i) {
      Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 300 + 50 * i, 900 + i);
      const std::string key = "walk_" + std::to_string(i);
      ASSERT_TRUE((*db)->Put(key, motion, Layout{}).ok());
      ASSERT_TRUE(StageMotionFeatures(db->get(), key, motion, *schema).ok());
    }
    ASSERT_TRUE((*db)->Commit().ok());
  }
  auto db = Database::Open(path);
  ASSERT_TRUE(db.ok());
  auto index = PoseIndex::Open(**db);
  ASSERT_TRUE(index.ok()) << index.status().ToString();
  auto query = (*index)->StoredFeatures("walk_1", 40);
  ASSERT_TRUE(query.ok());
  for (float bias : {0.0f, 0.75f}) {
    PoseSearchOptions options;
    options.k = 20;
    options.current = PoseLocation{"walk_1", 40};
    options.continuation_bias = bias;
    auto result = (*index)->Search(*query, options);
    ASSERT_TRUE(result.ok()) << result.status().ToString();
    ASSERT_EQ(result->matches.size(), 20u);
    bool saw_continuation = false;
    for (const PoseMatch& match : result->matches) {
      auto parts = ExplainCost(**index, *query, match, options);
      ASSERT_TRUE(parts.ok()) << parts.status().ToString();
      ASSERT_EQ(parts->features.size(), 4u);
      EXPECT_EQ(parts->features[3].feature, "facing");
      double sum = 0;
      for (const FeatureCost& feature : parts->features) {
        EXPECT_GE(feature.cost, 0.0);
        sum += feature.cost;
      }
      EXPECT_EQ(sum + parts->continuation_bias, parts->total);
      // The search sums in float, eight lanes: the same up to float rounding.
      EXPECT_NEAR(parts->total, match.cost, 1e-5 * std::max(1.0, std::fabs(parts->total)))
          << match.key << "@" << match.frame;
      const bool continues = match.key == "walk_1" && match.frame == 41;
      saw_continuation = saw_continuation || continues;
      EXPECT_EQ(parts->continuation_bias, continues ? -static_cast<double>(bias) : 0.0);
    }
    EXPECT_TRUE(saw_continuation);
  }
}

TEST(PoseCost, GroupPartsAndTheBiasSumToTheCost) {
  // Two named groups and one feature in none (reported as "other").
  auto schema = FeatureSchema::Parse(
      "feature feet position left_foot 0 2.5\nfeature hips_v velocity hips 0 0.5\n"
      "feature future trajectory hips 0.5 1\nfeature facing direction - 0.5 3\n"
      "group trajectory future facing\ngroup feet feet\n",
      "grouped.schema");
  ASSERT_TRUE(schema.ok()) << schema.status().ToString();
  PoseIndexMotion motion;
  motion.key = "walk";
  motion.complete_count = 64;
  std::vector<float> values;
  for (uint32_t f = 0; f < motion.complete_count; ++f) {
    for (uint32_t d = 0; d < schema->dimensions(); ++d) {
      values.push_back(std::sin(0.1f * f * (d + 1)) + 0.01f * d);
    }
  }
  std::vector<DimensionStats> stats(schema->dimensions(), DimensionStats{0.0, 20.0});
  motion.values = values;
  motion.stats = stats;
  auto index = PoseIndex::Build(*schema, {motion});
  ASSERT_TRUE(index.ok()) << index.status().ToString();
  auto query = (*index)->StoredFeatures("walk", 10);
  ASSERT_TRUE(query.ok());
  PoseSearchOptions options;
  options.k = 12;
  options.current = PoseLocation{"walk", 20};
  options.continuation_bias = 0.5f;
  auto result = (*index)->Search(*query, options);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  for (const PoseMatch& match : result->matches) {
    auto parts = ExplainCost(**index, *query, match, options);
    ASSERT_TRUE(parts.ok()) << parts.status().ToString();
    ASSERT_EQ(parts->groups.size(), 3u);
    EXPECT_EQ(parts->groups[0].group, "trajectory");
    EXPECT_EQ(parts->groups[1].group, "feet");
    EXPECT_EQ(parts->groups[2].group, "other");
    EXPECT_EQ(parts->groups[0].cost, parts->features[2].cost + parts->features[3].cost);
    EXPECT_EQ(parts->groups[1].cost, parts->features[0].cost);
    EXPECT_EQ(parts->groups[2].cost, parts->features[1].cost);
    double sum = 0;
    for (const GroupCost& group : parts->groups) sum += group.cost;
    EXPECT_NEAR(sum + parts->continuation_bias, parts->total,
                1e-12 * std::max(1.0, std::fabs(parts->total)));
    EXPECT_NEAR(parts->total, match.cost, 1e-5 * std::max(1.0, std::fabs(parts->total)))
        << match.frame;
  }
}

TEST(PoseCost, WithoutGroupsThereAreNoGroupParts) {
  auto schema = FeatureSchema::Parse("feature hips_v velocity hips 0 1\n", "plain.schema");
  ASSERT_TRUE(schema.ok());
  std::vector<float> values(3 * 4);
  for (size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(i);
  std::vector<DimensionStats> stats(3, DimensionStats{0.0, 4.0});
  auto index = PoseIndex::Build(*schema, {{"m", 0, 4, values, stats}});
  ASSERT_TRUE(index.ok());
  auto query = (*index)->StoredFeatures("m", 0);
  ASSERT_TRUE(query.ok());
  PoseMatch match;
  match.key = "m";
  match.frame = 2;
  auto parts = ExplainCost(**index, *query, match, {});
  ASSERT_TRUE(parts.ok());
  EXPECT_TRUE(parts->groups.empty());
  EXPECT_GT(parts->total, 0.0);
}

}  // namespace
}  // namespace mocapdb
