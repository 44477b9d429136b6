// PoseIndex over generated features: Search returns exactly the k best of a
// brute force written here from spec/features.md section 6 (cost in eight
// float lanes, ties by key then frame), with and without segments, exclusions,
// end margins and the continuation bias; the statistics are those of all
// frames together.
#include "mocapdb/pose_index.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>

namespace mocapdb {
namespace {

struct GeneratedMotion {
  std::string key;
  uint32_t first_complete = 0;
  uint32_t complete = 0;
  std::vector<float> values;
  std::vector<DimensionStats> stats;
};

FeatureSchema SchemaWith(int features) {
  std::string text;
  for (int i = 0; i < features; ++i) {
    text += "feature f" + std::to_string(i) +
            (i % 2 ? " trajectory hips 0." : " position hips 0.") + std::to_string(i) + " " +
            std::to_string(1 + i % 3) + "\n";
  }
  auto schema = FeatureSchema::Parse(text, "generated");
  EXPECT_TRUE(schema.ok()) << schema.status().ToString();
  return *schema;
}

// Smooth random walks, as pose features are, with some exact repeats for ties.
std::vector<GeneratedMotion> Generate(uint32_t dims, int motions, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> step(0.0f, 0.2f);
  std::vector<GeneratedMotion> out;
  for (int m = 0; m < motions; ++m) {
    GeneratedMotion g;
    g.key = std::to_string((m * 7919) % 1000);  // not in key order
    g.key.insert(g.key.begin(), 'm');
    g.first_complete = static_cast<uint32_t>(rng() % 5);
    g.complete = 20 + static_cast<uint32_t>(rng() % 300);
    std::vector<float> x(dims);
    for (float& v : x) v = step(rng) * 10;
    for (uint32_t f = 0; f < g.complete; ++f) {
      if (f % 37 != 5) {
        for (float& v : x) v += step(rng);
      }
      g.values.insert(g.values.end(), x.begin(), x.end());
    }
    g.stats.assign(dims, {});
    for (uint32_t f = 0; f < g.complete; ++f) {
      for (uint32_t d = 0; d < dims; ++d) {
        double v = g.values[size_t{f} * dims + d];
        double delta = v - g.stats[d].mean;
        g.stats[d].mean += delta / (f + 1);
        g.stats[d].m2 += delta * (v - g.stats[d].mean);
      }
    }
    out.push_back(std::move(g));
  }
  return out;
}

std::unique_ptr<PoseIndex> BuildIndex(const FeatureSchema& schema,
                                      const std::vector<GeneratedMotion>& motions) {
  std::vector<PoseIndexMotion> in;
  for (const GeneratedMotion& g : motions) {
    in.push_back({g.key, g.first_complete, g.complete, g.values, g.stats});
  }
  auto index = PoseIndex::Build(schema, std::move(in));
  EXPECT_TRUE(index.ok()) << index.status().ToString();
  return std::move(*index);
}

// Section 6's cost, written out independently of the scan.
float ReferenceCost(const std::vector<float>& q, const std::vector<float>& x) {
  const size_t stride = (q.size() + 7) / 8 * 8;
  float acc[8] = {};
  for (size_t d = 0; d < stride; d += 8) {
    for (size_t l = 0; l < 8; ++l) {
      float a = d + l < q.size() ? q[d + l] : 0.0f, b = d + l < x.size() ? x[d + l] : 0.0f;
      acc[l] += (a - b) * (a - b);
    }
  }
  return ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
}

struct Expected {
  std::string key;
  uint32_t frame;
  float cost;
  int64_t segment;
};

// Brute force over (key, frame) in key order; `allowed(key, frame)` returns the
// segment (>= -1) or -2 to leave the frame out.
template <typename Allowed>
std::vector<Expected> Reference(const PoseIndex& index, std::vector<GeneratedMotion> motions,
                                const std::vector<float>& q, size_t k, Allowed allowed,
                                const std::optional<PoseLocation>& current = {},
                                float bias = 0.0f) {
  std::sort(motions.begin(), motions.end(),
            [](const GeneratedMotion& a, const GeneratedMotion& b) { return a.key < b.key; });
  std::vector<Expected> all;
  for (const GeneratedMotion& g : motions) {
    for (uint32_t f = g.first_complete; f < g.first_complete + g.complete; ++f) {
      int64_t segment = allowed(g.key, f);
      if (segment < -1) continue;
      auto x = index.StoredFeatures(g.key, f);
      EXPECT_TRUE(x.ok());
      float cost = ReferenceCost(q, *x);
      if (current && current->key == g.key && current->frame + 1 == f) cost -= bias;
      all.push_back({g.key, f, cost, segment});
    }
  }
  std::stable_sort(all.begin(), all.end(),
                   [](const Expected& a, const Expected& b) { return a.cost < b.cost; });
  if (all.size() > k) all.resize(k);
  return all;
}

void ExpectSame(const PoseSearchResult& got, const std::vector<Expected>& want) {
  ASSERT_EQ(got.matches.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(got.matches[i].key, want[i].key) << i;
    EXPECT_EQ(got.matches[i].frame, want[i].frame) << i;
    EXPECT_EQ(got.matches[i].cost, want[i].cost) << i;
    EXPECT_EQ(got.matches[i].segment, want[i].segment) << i;
  }
  EXPECT_FALSE(got.budget_exhausted);
}

class PoseIndexRandom : public ::testing::TestWithParam<int> {};

TEST_P(PoseIndexRandom, SearchIsTheExactKBestWithTiesByKeyThenFrame) {
  const int features = GetParam();
  FeatureSchema schema = SchemaWith(features);
  auto motions = Generate(schema.dimensions(), 40, 100 + features);
  auto index = BuildIndex(schema, motions);
  std::mt19937_64 rng(features);
  for (int trial = 0; trial < 30; ++trial) {
    const GeneratedMotion& from = motions[rng() % motions.size()];
    uint32_t frame = from.first_complete + static_cast<uint32_t>(rng() % from.complete);
    auto q = index->StoredFeatures(from.key, frame);
    ASSERT_TRUE(q.ok()) << q.status().ToString();
    if (trial % 3 == 1) {
      for (float& v : *q) v += 0.3f;  // a query between frames
    }
    for (size_t k : {size_t{1}, size_t{10}, size_t{64}}) {
      PoseSearchOptions options;
      options.k = k;
      auto got = index->Search(*q, options);
      ASSERT_TRUE(got.ok()) << got.status().ToString();
      ExpectSame(
          *got, Reference(*index, motions, *q, k, [](const std::string&, uint32_t) { return -1; }));
      auto brute = index->SearchBruteForce(*q, options);
      ASSERT_TRUE(brute.ok());
      EXPECT_EQ(brute->evaluated_frames, index->frame_count());
      if (k == 1) {
        EXPECT_LT(got->evaluated_frames, index->frame_count());
      }
    }
  }
}

TEST_P(PoseIndexRandom, SegmentsExclusionsMarginsAndContinuationAreHonoured) {
  FeatureSchema schema = SchemaWith(GetParam());
  auto motions = Generate(schema.dimensions(), 30, 7 + GetParam());
  auto index = BuildIndex(schema, motions);
  std::mt19937_64 rng(99);
  for (int trial = 0; trial < 20; ++trial) {
    PoseSearchOptions options;
    options.k = 1 + rng() % 12;
    options.end_margin = static_cast<uint32_t>(rng() % 30);
    std::vector<PoseSegment> segments;
    for (int s = 0; s < 12; ++s) {
      const GeneratedMotion& g = motions[rng() % motions.size()];
      uint32_t a = static_cast<uint32_t>(rng() % (g.first_complete + g.complete + 10));
      segments.push_back({g.key, {a, a + 1 + static_cast<uint32_t>(rng() % 120)}});
    }
    const GeneratedMotion& cur = motions[rng() % motions.size()];
    uint32_t cur_frame = cur.first_complete + static_cast<uint32_t>(rng() % cur.complete);
    options.excluded.push_back({cur.key, {cur_frame > 30 ? cur_frame - 30 : 0, cur_frame + 30}});
    options.excluded.push_back({motions[0].key, {0, 1u << 30}});
    const bool filtered = trial % 2 == 0;
    if (filtered) options.segments = segments;
    if (trial % 4 < 2) {
      options.current = PoseLocation{cur.key, cur_frame + 30};
      options.continuation_bias = 0.5f;
    }
    auto q = index->StoredFeatures(cur.key, cur_frame);
    ASSERT_TRUE(q.ok());
    auto got = index->Search(*q, options);
    ASSERT_TRUE(got.ok()) << got.status().ToString();
    std::map<std::string, std::pair<uint32_t, uint32_t>> runs;
    for (const GeneratedMotion& g : motions) runs[g.key] = {g.first_complete, g.complete};
    auto allowed = [&](const std::string& key, uint32_t f) -> int64_t {
      for (const ExcludedFrames& e : options.excluded) {
        if (e.key == key && f >= e.frames.begin && f < e.frames.end) return -2;
      }
      auto [first, count] = runs[key];
      if (f + options.end_margin >= first + count) return -2;
      if (!filtered) return -1;
      for (size_t s = 0; s < segments.size(); ++s) {
        if (segments[s].key == key && f >= segments[s].frames.begin && f < segments[s].frames.end)
          return static_cast<int64_t>(s);
      }
      return -2;
    };
    ExpectSame(*got, Reference(*index, motions, *q, options.k, allowed, options.current,
                               options.continuation_bias));
    for (const PoseMatch& m : got->matches) {
      if (filtered) {
        const PoseSegment& s = segments[m.segment];
        EXPECT_EQ(s.key, m.key);
        EXPECT_TRUE(m.frame >= s.frames.begin && m.frame < s.frames.end);
        EXPECT_EQ(m.segment_frames.begin, s.frames.begin);
      }
    }
    auto brute = index->SearchBruteForce(*q, options);
    ASSERT_TRUE(brute.ok());
    EXPECT_EQ(brute->candidate_frames, got->candidate_frames);
  }
}

// Many segments piled on few motions (the shape of a PhaseQuery whose hits
// overlap): every frame belongs to the first segment holding it, and the
// candidate count is that of the union.
TEST_P(PoseIndexRandom, HeavilyOverlappingSegmentsGiveEachFrameToTheFirst) {
  FeatureSchema schema = SchemaWith(GetParam());
  auto motions = Generate(schema.dimensions(), 6, 31 + GetParam());
  auto index = BuildIndex(schema, motions);
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 6; ++trial) {
    std::vector<PoseSegment> segments;
    for (int s = 0; s < 80; ++s) {
      const GeneratedMotion& g = motions[rng() % 2];
      uint32_t a = static_cast<uint32_t>(rng() % (g.first_complete + g.complete));
      segments.push_back({g.key, {a, a + static_cast<uint32_t>(rng() % 60)}});  // some empty
    }
    PoseSearchOptions options;
    options.k = 400;
    options.segments = segments;
    auto q = index->StoredFeatures(motions[2].key, motions[2].first_complete + 3);
    ASSERT_TRUE(q.ok());
    auto got = index->Search(*q, options);
    ASSERT_TRUE(got.ok()) << got.status().ToString();
    uint64_t union_frames = 0;
    auto allowed = [&](const std::string& key, uint32_t f) -> int64_t {
      for (size_t s = 0; s < segments.size(); ++s) {
        if (segments[s].key == key && f >= segments[s].frames.begin && f < segments[s].frames.end)
          return static_cast<int64_t>(s);
      }
      return -2;
    };
    for (const GeneratedMotion& g : motions) {
      for (uint32_t f = g.first_complete; f < g.first_complete + g.complete; ++f) {
        union_frames += allowed(g.key, f) >= 0;
      }
    }
    EXPECT_EQ(got->candidate_frames, union_frames);
    ExpectSame(*got, Reference(*index, motions, *q, options.k, allowed));
  }
}

// Search takes the block tree when at least half the rows are candidates and
// the block scan below that (spec/features.md 6.1): both give the brute
// force's result, on either side of the switch, on a tree of four levels
// (about 26,000 rows: 1,600 leaves, 100 nodes, 7, the root).
TEST_P(PoseIndexRandom, TheTreeAndTheBlockScanAreExactOnEitherSideOfTheSwitch) {
  FeatureSchema schema = SchemaWith(GetParam());
  auto motions = Generate(schema.dimensions(), 160, 61 + GetParam());
  auto index = BuildIndex(schema, motions);
  ASSERT_GT(index->frame_count(), 16u * 16 * 16 * 6);
  std::mt19937_64 rng(17);
  for (double excluded_share : {0.0, 0.3, 0.45, 0.55, 0.7, 0.95}) {
    std::set<std::string> excluded;
    for (size_t m = 0; m < motions.size() * excluded_share; ++m) excluded.insert(motions[m].key);
    PoseSearchOptions options;
    for (const std::string& key : excluded) options.excluded.push_back({key, {0, 1u << 30}});
    for (int trial = 0; trial < 12; ++trial) {
      const GeneratedMotion& from = motions[rng() % motions.size()];
      auto q = index->StoredFeatures(
          from.key, from.first_complete + static_cast<uint32_t>(rng() % from.complete));
      ASSERT_TRUE(q.ok());
      if (trial % 2 == 1) {
        for (float& v : *q) v += 0.5f;
      }
      options.k = trial % 3 == 0 ? 1 : 7;
      auto got = index->Search(*q, options);
      ASSERT_TRUE(got.ok()) << got.status().ToString();
      ExpectSame(*got, Reference(*index, motions, *q, options.k,
                                 [&](const std::string& key, uint32_t) -> int64_t {
                                   return excluded.count(key) ? -2 : -1;
                                 }));
      EXPECT_LT(got->evaluated_frames, got->candidate_frames) << excluded_share;  // it prunes
    }
  }
}

// Hundreds of overlapping segments in scrambled order over many motions (the
// bitmap and heap ways of search/segment_owners.cc), with exclusions, an end
// margin and the continuation row: the k best of the brute force that gives
// each frame to its first segment.
TEST_P(PoseIndexRandom, ScrambledOverlappingSegmentsOverManyMotionsAreExact) {
  FeatureSchema schema = SchemaWith(GetParam());
  auto motions = Generate(schema.dimensions(), 30, 61 + GetParam());
  auto index = BuildIndex(schema, motions);
  std::mt19937_64 rng(61);
  for (int trial = 0; trial < 6; ++trial) {
    std::vector<PoseSegment> segments;
    for (int s = 0; s < 400; ++s) {
      const GeneratedMotion& g = motions[rng() % motions.size()];
      uint32_t a = static_cast<uint32_t>(rng() % (g.first_complete + g.complete));
      segments.push_back({g.key, {a, a + static_cast<uint32_t>(rng() % (trial < 3 ? 80 : 8))}});
    }
    const GeneratedMotion& cur = motions[rng() % motions.size()];
    const uint32_t cur_frame = cur.first_complete + static_cast<uint32_t>(rng() % cur.complete);
    PoseSearchOptions options;
    options.k = 50;
    options.segments = segments;
    options.end_margin = static_cast<uint32_t>(rng() % 10);
    options.excluded.push_back({cur.key, {cur_frame > 5 ? cur_frame - 5 : 0, cur_frame + 5}});
    options.current = PoseLocation{cur.key, cur_frame + 5};
    options.continuation_bias = 0.5f;
    auto q = index->StoredFeatures(cur.key, cur_frame);
    ASSERT_TRUE(q.ok());
    std::map<std::string, std::pair<uint32_t, uint32_t>> runs;
    for (const GeneratedMotion& g : motions) runs[g.key] = {g.first_complete, g.complete};
    auto allowed = [&](const std::string& key, uint32_t f) -> int64_t {
      const ExcludedFrames& e = options.excluded[0];
      if (e.key == key && f >= e.frames.begin && f < e.frames.end) return -2;
      auto [first, count] = runs[key];
      if (f + options.end_margin >= first + count) return -2;
      for (size_t s = 0; s < segments.size(); ++s) {
        if (segments[s].key == key && f >= segments[s].frames.begin && f < segments[s].frames.end)
          return static_cast<int64_t>(s);
      }
      return -2;
    };
    uint64_t passing = 0;
    for (const GeneratedMotion& g : motions) {
      for (uint32_t f = g.first_complete; f < g.first_complete + g.complete; ++f) {
        passing += allowed(g.key, f) >= 0;
      }
    }
    auto got = index->Search(*q, options);
    ASSERT_TRUE(got.ok()) << got.status().ToString();
    EXPECT_EQ(got->candidate_frames, passing);
    ExpectSame(*got, Reference(*index, motions, *q, options.k, allowed, options.current,
                               options.continuation_bias));
  }
}

INSTANTIATE_TEST_SUITE_P(Dimensions, PoseIndexRandom, ::testing::Values(1, 4, 11));

TEST(PoseIndex, StatisticsAreThoseOfAllFramesTogether) {
  FeatureSchema schema = SchemaWith(3);
  auto motions = Generate(schema.dimensions(), 12, 5);
  auto index = BuildIndex(schema, motions);
  const uint32_t dims = schema.dimensions();
  std::vector<double> sum(dims), mean(dims), m2(dims);
  double n = 0;
  for (const GeneratedMotion& g : motions) {
    n += g.complete;
    for (size_t i = 0; i < g.values.size(); ++i) sum[i % dims] += g.values[i];
  }
  for (uint32_t d = 0; d < dims; ++d) mean[d] = sum[d] / n;
  for (const GeneratedMotion& g : motions) {
    for (size_t i = 0; i < g.values.size(); ++i) {
      m2[i % dims] += (g.values[i] - mean[i % dims]) * (g.values[i] - mean[i % dims]);
    }
  }
  uint32_t d = 0;
  for (const FeatureSpec& f : schema.features()) {
    uint32_t c = ValueCount(f.quantity);
    double variance = 0;
    for (uint32_t i = 0; i < c; ++i) variance += m2[d + i] / n;
    for (uint32_t i = 0; i < c; ++i) {
      EXPECT_NEAR(index->mean(d + i), mean[d + i], 1e-9 * (1 + std::abs(mean[d + i])));
      EXPECT_NEAR(index->scale(d + i), std::sqrt(variance / c), 1e-9 * std::sqrt(variance));
    }
    d += c;
  }
  EXPECT_LE(index->bound_bytes() * 4, index->feature_bytes());  // about 1/8 + 1/32
}

TEST(PoseIndex, ABudgetOfZeroReturnsWhatItHasFlagged) {
  FeatureSchema schema = SchemaWith(4);
  auto motions = Generate(schema.dimensions(), 40, 1);
  auto index = BuildIndex(schema, motions);
  auto q = index->StoredFeatures(motions[3].key, motions[3].first_complete);
  ASSERT_TRUE(q.ok());
  PoseSearchOptions options;
  options.budget = std::chrono::microseconds(0);
  auto got = index->Search(*q, options);
  ASSERT_TRUE(got.ok());
  EXPECT_TRUE(got->budget_exhausted);
  EXPECT_LT(got->evaluated_frames, index->frame_count());
}

TEST(PoseIndex, BadQueriesAndOptionsAreErrors) {
  FeatureSchema schema = SchemaWith(2);
  auto index = BuildIndex(schema, Generate(schema.dimensions(), 3, 2));
  std::vector<float> short_query(2);
  EXPECT_TRUE(index->Search(short_query, {}).status().IsInvalidArgument());
  std::vector<float> q(schema.dimensions());
  PoseSearchOptions options;
  options.k = 0;
  EXPECT_TRUE(index->Search(q, options).status().IsInvalidArgument());
  options.k = 1;
  options.excluded.push_back({"nope", {0, 1}});
  EXPECT_EQ(index->Search(q, options).status().message(), "pose search: no motion 'nope'");
  EXPECT_TRUE(index->StoredFeatures("nope", 0).status().IsNotFound());
  EXPECT_TRUE(index->StoredFeatures("m0", 1u << 30).status().IsInvalidArgument());
  q[1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(index->Search(q, {}).status().message(), "pose search: query value 1 is not finite");
}

// A k beyond the candidates (a caller asking for all of them in order) gives
// every candidate, ordered, without reserving k rows or inserting in O(k).
TEST(PoseIndex, AKBeyondTheCandidatesGivesThemAllInOrder) {
  FeatureSchema schema = SchemaWith(3);
  auto motions = Generate(schema.dimensions(), 12, 9);
  auto index = BuildIndex(schema, motions);
  auto q = index->StoredFeatures(motions[3].key, motions[3].first_complete + 7);
  ASSERT_TRUE(q.ok());
  PoseSearchOptions options;
  options.k = size_t{1} << 40;
  auto got = index->Search(*q, options);
  ASSERT_TRUE(got.ok()) << got.status().ToString();
  EXPECT_EQ(got->matches.size(), index->frame_count());
  ExpectSame(*got, Reference(*index, motions, *q, index->frame_count(),
                             [](const std::string&, uint32_t) { return -1; }));
}

TEST(PoseIndex, AFeatureThatIsNotFiniteIsAnErrorNamingItsPlace) {
  FeatureSchema schema = SchemaWith(2);
  auto motions = Generate(schema.dimensions(), 3, 2);
  const uint32_t dims = schema.dimensions();
  motions[1].values[size_t{4} * dims + 1] = std::numeric_limits<float>::infinity();
  std::vector<PoseIndexMotion> in;
  for (const GeneratedMotion& g : motions) {
    in.push_back({g.key, g.first_complete, g.complete, g.values, g.stats});
  }
  auto index = PoseIndex::Build(schema, std::move(in));
  ASSERT_TRUE(index.status().IsInvalidArgument());
  EXPECT_EQ(index.status().message(), "pose index: motion '" + motions[1].key + "' frame " +
                                          std::to_string(motions[1].first_complete + 4) +
                                          ": feature value 1 is not finite (inf)");
}

}  // namespace
}  // namespace mocapdb
