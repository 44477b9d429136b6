// A library split into 4 shards (by hash and by key prefix) answers every read
// exactly as the whole database does, through the C++ API: the same keys and
// frames, the same query hits in the same order, the same selections
// (choices, distances, iteration numbers and counts) and the same pose matches
// (keys, frames, costs, segments). On a generated corpus and on the shared CMU
// data, where two skeletons and two layouts meet.
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "mocapdb/candidate_source.h"
#include "mocapdb/catalog.h"
#include "mocapdb/database.h"
#include "mocapdb/phase_query.h"
#include "mocapdb/pose_index.h"
#include "mocapdb/selector.h"
#include "tests/catalog/library_support.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::TempDir;

template <typename T>
bool SameBytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

std::string Describe(const QueryHit& hit) {
  std::ostringstream text;
  text.precision(17);
  text << hit.key << " " << hit.start_ms << "-" << hit.end_ms << " ";
  if (hit.start_frame) {
    text << *hit.start_frame << ":" << *hit.end_frame;
  } else {
    text << (hit.raw_data_damaged ? "damaged" : "-");
  }
  for (const MatchedPhase& phase : hit.phases) {
    text << " " << phase.channel << "=" << phase.value << "@" << phase.start_ms << "-"
         << phase.end_ms;
  }
  return text.str();
}

std::vector<std::string> Hits(const PhaseIndex& index, const std::string& text) {
  auto query = PhaseQuery::Parse(text, index);
  EXPECT_TRUE(query.ok()) << query.status().ToString();
  if (!query.ok()) return {};
  auto hits = Evaluate(index, *query);
  EXPECT_TRUE(hits.ok()) << hits.status().ToString();
  std::vector<std::string> described;
  for (const QueryHit& hit : *hits) described.push_back(Describe(hit));
  return described;
}

std::string Describe(const SelectionReport& report) {
  std::ostringstream text;
  text.precision(17);
  for (const Choice& choice : report.choices) {
    text << choice.key << " " << choice.start_frame << ":" << choice.end_frame << " "
         << choice.distance << " " << choice.under_threshold << " #" << choice.iteration << " "
         << choice.frames.frame_count << " frames\n";
  }
  text << report.iterations << " compared, " << report.abandoned << " abandoned, "
       << report.skipped_no_motion << "/" << report.skipped_other_skeleton << "/"
       << report.skipped_no_frames << " skipped";
  return text.str();
}

std::string Select(MotionStore* store, const PhaseIndex& index, const std::string& query_text,
                   const std::string& after, const SelectOptions& options) {
  auto query = PhaseQuery::Parse(query_text, index);
  EXPECT_TRUE(query.ok()) << query.status().ToString();
  auto cursor = QueryCursor::Open(index, *query);
  EXPECT_TRUE(cursor.ok());
  QueryCandidateSource source(std::move(cursor).value());
  auto selector = Selector::Create(store, options);
  EXPECT_TRUE(selector.ok());
  auto current = store->Find(after);
  EXPECT_TRUE(current.ok()) << current.status().ToString();
  if (!current.ok()) return "";
  EXPECT_TRUE(
      selector->SetCurrent(*current, std::nullopt, FrameMetric::AllJoints(current->joint_count()))
          .ok());
  auto report = selector->Select(&source);
  EXPECT_TRUE(report.ok()) << report.status().ToString();
  if (!report.ok()) return "";
  return Describe(*report) + ", " + std::to_string(source.hits_without_frames()) +
         " without frames";
}

std::string Match(const PoseIndex& index, const PhaseIndex& phases, const std::string& key,
                  uint32_t frame, const std::string& filter) {
  auto features = index.StoredFeatures(key, frame);
  EXPECT_TRUE(features.ok()) << features.status().ToString();
  if (!features.ok()) return "";
  PoseSearchOptions options;
  options.k = 12;
  options.excluded.push_back({key, {frame > 10 ? frame - 10 : 0, frame + 11}});
  options.current = PoseLocation{key, frame};
  options.continuation_bias = 0.25f;
  if (!filter.empty()) options.filter = *PhaseQuery::Parse(filter, phases);
  auto result = index.Search(*features, options);
  EXPECT_TRUE(result.ok()) << result.status().ToString();
  if (!result.ok()) return "";
  std::ostringstream text;
  text.precision(9);
  for (const PoseMatch& match : result->matches) {
    text << match.key << "@" << match.frame << " " << match.cost << " segment " << match.segment
         << " " << match.segment_frames.begin << ":" << match.segment_frames.end << "\n";
  }
  text << result->candidate_frames << " candidates, " << result->evaluated_frames << " evaluated";
  return text.str();
}

// Everything read from `whole` and from `catalog` compared, with the queries,
// selections and matches given.
struct Workload {
  std::vector<std::string> queries;
  std::vector<std::pair<std::string, std::string>> selections;  // after, query
  std::vector<std::pair<std::string, uint32_t>> match_points;
  std::string match_filter;
};

void ExpectSameAnswers(const std::string& whole_path, const std::string& catalog_path,
                       const Workload& work) {
  auto whole = Database::Open(whole_path);
  ASSERT_TRUE(whole.ok()) << whole.status().ToString();
  auto catalog = Catalog::Open(catalog_path);
  ASSERT_TRUE(catalog.ok()) << catalog.status().ToString();
  ASSERT_EQ((*catalog)->shard_count(), 4u);

  // Keys and motions, bit for bit.
  ASSERT_EQ((*catalog)->Keys(), (*whole)->Keys());
  for (const std::string& key : (*whole)->Keys()) {
    auto expected = (*whole)->Find(key);
    auto found = (*catalog)->Find(key);
    ASSERT_TRUE(expected.ok() && found.ok()) << key;
    EXPECT_EQ(found->frame_count(), expected->frame_count()) << key;
    EXPECT_EQ(found->layout(), expected->layout()) << key;
    auto expected_motion = (*whole)->ReadMotion(*expected, {0, expected->frame_count()});
    auto motion = (*catalog)->DatabaseOf(*found).ReadMotion(*found, {0, found->frame_count()});
    ASSERT_TRUE(expected_motion.ok() && motion.ok()) << key;
    EXPECT_TRUE(SameBytes(motion->rotations, expected_motion->rotations)) << key;
    EXPECT_TRUE(SameBytes(motion->translations, expected_motion->translations)) << key;
  }

  auto whole_phases = PhaseIndex::Open(**whole);
  auto phases = (*catalog)->OpenPhaseIndex();
  ASSERT_TRUE(whole_phases.ok() && phases.ok()) << phases.status().ToString();
  for (const std::string& query : work.queries) {
    const std::vector<std::string> expected = Hits(*whole_phases, query);
    EXPECT_FALSE(expected.empty()) << query;
    EXPECT_EQ(Hits(*phases, query), expected) << query;
  }

  for (const auto& [after, query] : work.selections) {
    for (const char* pick : {"first", "best", "k=4"}) {
      SelectOptions options;
      ASSERT_TRUE(ParseSelectMode(pick, &options).ok());
      if (options.mode == SelectMode::kFirst) options.threshold = 40.0;
      DatabaseMotionStore whole_store(**whole);
      CatalogMotionStore store(**catalog);
      const std::string expected = Select(&whole_store, *whole_phases, query, after, options);
      EXPECT_EQ(Select(&store, *phases, query, after, options), expected)
          << after << " " << query << " " << pick;
    }
  }

  auto whole_poses = PoseIndex::Open(**whole);
  auto poses = (*catalog)->OpenPoseIndex();
  ASSERT_TRUE(whole_poses.ok() && poses.ok()) << poses.status().ToString();
  EXPECT_EQ((*poses)->frame_count(), (*whole_poses)->frame_count());
  for (const auto& [key, frame] : work.match_points) {
    for (const std::string& filter : {std::string(), work.match_filter}) {
      EXPECT_EQ(Match(**poses, *phases, key, frame, filter),
                Match(**whole_poses, *whole_phases, key, frame, filter))
          << key << "@" << frame << " " << filter;
    }
  }
}

class GeneratedLibrary : public ::testing::TestWithParam<const char*> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    whole_ = new std::string(testing::BuildGeneratedLibrary(dir_->path()));
  }
  static void TearDownTestSuite() {
    delete whole_;
    delete dir_;
  }
  static TempDir* dir_;
  static std::string* whole_;
};
TempDir* GeneratedLibrary::dir_ = nullptr;
std::string* GeneratedLibrary::whole_ = nullptr;

TEST_P(GeneratedLibrary, FourShardsAnswerAsTheWholeDatabase) {
  ASSERT_FALSE(whole_->empty());
  const std::string catalog =
      testing::ShardInto4(*whole_, GetParam(), dir_->path() / (std::string("by-") + GetParam()));
  ASSERT_FALSE(catalog.empty());
  ExpectSameAnswers(
      *whole_, catalog,
      {.queries = {"ForwardD", "Dribble=ForwardD & Hand=Rhand", "StillD | BackwardD",
                   "ForwardD then[<=500ms] StillD",
                   "ForwardD{>=200ms} & key in (synth_0003, synth_0011)"},
       .selections = {{"synth_0001", "ForwardD"}, {"synth_0007", "StillD | BackwardD"}},
       .match_points = {{"synth_0001", 120}, {"synth_0010", 30}},
       .match_filter = "Dribble=ForwardD"});
}

INSTANTIATE_TEST_SUITE_P(By, GeneratedLibrary, ::testing::Values("hash", "key-prefix"),
                         [](const auto& info) {
                           return std::string(info.param) == "hash" ? "Hash" : "KeyPrefix";
                         });

TEST(CmuLibrary, FourShardsAnswerAsTheWholeDatabase) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  TempDir dir;
  const std::string whole = testing::BuildCmuLibrary(dir.path(), data);
  ASSERT_FALSE(whole.empty());
  for (const char* by : {"hash", "key-prefix"}) {
    SCOPED_TRACE(by);
    const std::string catalog = testing::ShardInto4(whole, by, dir / by);
    ASSERT_FALSE(catalog.empty());
    ExpectSameAnswers(whole, catalog,
                      {.queries = {"ForwardD", "Dribble=ForwardD & Hand=Rhand", "Crossover | Shoot",
                                   "Rhand then[<=1000ms] Lhand"},
                       .selections = {{"006_01", "ForwardD"}, {"131_01", "ForwardD"}},
                       .match_points = {{"006_02", 100}, {"131_02", 300}},
                       .match_filter = "BackwardD"});
  }
}

}  // namespace
}  // namespace mocapdb
