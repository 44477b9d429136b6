// Features stored in a real Database: computed and committed with the motions,
// combined exactly (adding a motion later gives the index built from scratch),
// filtered by a real PhaseQuery; a motion whose features are missing or stale
// (even after a same-length replacement) is left out and named, and damaged
// feature bytes are an error, never a silently skipped frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/annotation_import.h"
#include "mocapdb/database.h"
#include "mocapdb/feature_store.h"
#include "mocapdb/phase_query.h"
#include "mocapdb/pose_index.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::TempDir;

std::string Key(int i) { return "walk_" + std::to_string(i); }

Motion MotionOf(int i) {
  return synth::GenerateMotion(synth::CmuLikeSkeleton(), 400 + 37 * i, 500 + i);
}

// Puts motions [from, to) with their features, in one commit.
void PutWithFeatures(const std::string& path, int from, int to) {
  auto db = Database::Open(path, {.read_only = false, .create_if_missing = true});
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  ASSERT_TRUE(StageFeatureSchema(db->get(), FeatureSchema::Default()).ok());
  for (int i = from; i < to; ++i) {
    Motion motion = MotionOf(i);
    ASSERT_TRUE((*db)->Put(Key(i), motion, Layout{}).ok());
    Status staged = StageMotionFeatures(db->get(), Key(i), motion, FeatureSchema::Default());
    ASSERT_TRUE(staged.ok()) << staged.ToString();
  }
  ASSERT_TRUE((*db)->Commit().ok());
}

std::unique_ptr<PoseIndex> OpenIndex(const std::string& path, std::unique_ptr<Database>* db_out) {
  auto db = Database::Open(path);
  EXPECT_TRUE(db.ok()) << db.status().ToString();
  auto index = PoseIndex::Open(**db);
  EXPECT_TRUE(index.ok()) << index.status().ToString();
  if (index.ok()) {
    EXPECT_TRUE((*index)->left_out().empty()) << (*index)->left_out()[0].reason;
  }
  *db_out = std::move(*db);
  return index.ok() ? std::move(*index) : nullptr;
}

TEST(PoseDatabase, AddingAMotionLaterGivesTheIndexBuiltFromScratch) {
  TempDir dir;
  const std::string incremental = (dir / "incremental.mocap").string();
  const std::string scratch = (dir / "scratch.mocap").string();
  PutWithFeatures(incremental, 0, 5);
  PutWithFeatures(incremental, 5, 6);
  PutWithFeatures(scratch, 0, 6);
  std::unique_ptr<Database> a_db, b_db;
  auto a = OpenIndex(incremental, &a_db);
  auto b = OpenIndex(scratch, &b_db);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->frame_count(), b->frame_count());
  for (uint32_t d = 0; d < a->dimensions(); ++d) {
    EXPECT_EQ(a->mean(d), b->mean(d)) << d;
    EXPECT_EQ(a->scale(d), b->scale(d)) << d;
  }
  for (int i = 0; i < 6; ++i) {
    auto q = a->StoredFeatures(Key(i), 100);
    ASSERT_TRUE(q.ok());
    PoseSearchOptions options;
    options.k = 8;
    options.excluded.push_back({Key(i), {70, 130}});
    auto ra = a->Search(*q, options);
    auto rb = b->Search(*q, options);
    ASSERT_TRUE(ra.ok() && rb.ok());
    ASSERT_EQ(ra->matches.size(), 8u);
    for (size_t m = 0; m < 8; ++m) {
      EXPECT_EQ(ra->matches[m].key, rb->matches[m].key);
      EXPECT_EQ(ra->matches[m].frame, rb->matches[m].frame);
      EXPECT_EQ(ra->matches[m].cost, rb->matches[m].cost);
    }
  }
  // Frames near the end lack their future samples and are never indexed.
  EXPECT_TRUE(a->StoredFeatures(Key(0), 399).status().IsInvalidArgument());
  EXPECT_TRUE(a->StoredFeatures(Key(0), 279).ok());
  EXPECT_FALSE(a->StoredFeatures(Key(0), 280).ok());
}

TEST(PoseDatabase, APhaseQueryFilterKeepsOnlyFramesInsideItsHits) {
  TempDir dir;
  const std::string path = (dir / "phases.mocap").string();
  PutWithFeatures(path, 0, 6);
  {
    auto db = Database::Open(path, {.read_only = false});
    ASSERT_TRUE(db.ok());
    std::vector<std::pair<std::string, Annotations>> phases;
    for (int i = 0; i < 6; ++i) {
      auto eaf = dir / (Key(i) + ".eaf");
      testing::WriteFileOrDie(eaf, synth::GenerateElan(Key(i), 400 + 37 * i, 1.0 / 120, 500 + i));
      auto annotations = ReadAnnotationFile(eaf);
      ASSERT_TRUE(annotations.ok()) << annotations.status().ToString();
      phases.emplace_back(Key(i), std::move(*annotations));
    }
    ASSERT_TRUE(StagePhases(db->get(), phases).ok());
    ASSERT_TRUE((*db)->Commit().ok());
  }
  std::unique_ptr<Database> db;
  auto index = OpenIndex(path, &db);
  ASSERT_TRUE(index);
  auto phase_index = PhaseIndex::Open(*db);
  ASSERT_TRUE(phase_index.ok());
  auto query = PhaseQuery::Parse("Dribble=ForwardD & Hand=Rhand", *phase_index);
  ASSERT_TRUE(query.ok()) << query.status().ToString();
  auto hits = Evaluate(*phase_index, *query);
  ASSERT_TRUE(hits.ok());
  ASSERT_GT(hits->size(), 2u);
  std::vector<PoseSegment> segments;
  for (const QueryHit& hit : *hits) {
    segments.push_back({std::string(hit.key), {*hit.start_frame, *hit.end_frame}});
  }
  auto q = index->StoredFeatures(Key(2), 50);
  ASSERT_TRUE(q.ok());
  PoseSearchOptions by_query;
  by_query.k = 20;
  by_query.filter = *query;
  PoseSearchOptions by_segments = by_query;
  by_segments.filter.reset();
  by_segments.segments = segments;
  auto got = index->Search(*q, by_query);
  auto brute = index->SearchBruteForce(*q, by_segments);
  ASSERT_TRUE(got.ok() && brute.ok()) << got.status().ToString();
  ASSERT_FALSE(got->matches.empty());
  ASSERT_EQ(got->matches.size(), brute->matches.size());
  uint64_t inside = 0;
  for (const QueryHit& hit : *hits) inside += *hit.end_frame - *hit.start_frame;
  EXPECT_LE(got->candidate_frames, inside);
  for (size_t m = 0; m < got->matches.size(); ++m) {
    const PoseMatch& match = got->matches[m];
    EXPECT_EQ(match.key, brute->matches[m].key);
    EXPECT_EQ(match.frame, brute->matches[m].frame);
    EXPECT_EQ(match.cost, brute->matches[m].cost);
    ASSERT_GE(match.segment, 0);
    const QueryHit& hit = (*hits)[match.segment];
    EXPECT_EQ(hit.key, match.key);
    EXPECT_GE(match.frame, *hit.start_frame);
    EXPECT_LT(match.frame, *hit.end_frame);
  }
}

// The motions the index left out, as "key: reason" lines.
std::vector<std::string> LeftOut(const PoseIndex& index) {
  std::vector<std::string> lines;
  for (const LeftOutMotion& m : index.left_out()) lines.push_back(m.key + ": " + m.reason);
  return lines;
}

// Every match of a search from `from`, over the whole index.
std::vector<std::string> MatchedKeys(const PoseIndex& index, const std::string& from) {
  auto q = index.StoredFeatures(from, 100);
  EXPECT_TRUE(q.ok()) << q.status().ToString();
  PoseSearchOptions options;
  options.k = index.frame_count();
  auto result = index.Search(*q, options);
  EXPECT_TRUE(result.ok());
  std::vector<std::string> keys;
  for (const PoseMatch& m : result->matches) {
    if (keys.empty() || keys.back() != m.key) keys.emplace_back(m.key);
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

TEST(PoseDatabase, AMotionWithoutFeaturesIsLeftOutAndNamed) {
  TempDir dir;
  const std::string path = (dir / "bare.mocap").string();
  PutWithFeatures(path, 0, 3);
  auto db = Database::Open(path, {.read_only = false});
  ASSERT_TRUE(db.ok());
  ASSERT_TRUE((*db)->Put("bare", MotionOf(4), Layout{}).ok());
  ASSERT_TRUE((*db)->Commit().ok());
  auto index = PoseIndex::Open(**db);
  ASSERT_TRUE(index.ok()) << index.status().ToString();
  EXPECT_EQ((*index)->motion_count(), 3u);
  ASSERT_EQ(LeftOut(**index).size(), 1u);
  EXPECT_NE(LeftOut(**index)[0].find("bare: " + path +
                                     ": motion 'bare' has no features (run mocapdb features"),
            std::string::npos)
      << LeftOut(**index)[0];
  EXPECT_EQ(MatchedKeys(**index, Key(0)), (std::vector<std::string>{Key(0), Key(1), Key(2)}));
  auto from_bare = (*index)->StoredFeatures("bare", 100);
  ASSERT_FALSE(from_bare.ok());
  EXPECT_NE(from_bare.status().message().find("left out: " + path + ": motion 'bare'"),
            std::string_view::npos)
      << from_bare.status().message();
}

TEST(PoseDatabase, AReplacedMotionsOldFeaturesAreStaleEvenAtTheSameLength) {
  TempDir dir;
  const std::string path = (dir / "stale.mocap").string();
  PutWithFeatures(path, 0, 3);
  auto db = Database::Open(path, {.read_only = false});
  ASSERT_TRUE(db.ok());
  // Another length: the header says so.
  ASSERT_TRUE((*db)->Put(Key(1), MotionOf(7), Layout{}, /*replace=*/true).ok());
  // The same length and rate, other poses: only the content fingerprint sees it.
  Motion same_length = synth::GenerateMotion(synth::CmuLikeSkeleton(), 400 + 37 * 2, 9002);
  ASSERT_EQ(same_length.frame_count, MotionOf(2).frame_count);
  ASSERT_EQ(same_length.frame_time, MotionOf(2).frame_time);
  ASSERT_TRUE((*db)->Put(Key(2), same_length, Layout{}, /*replace=*/true).ok());
  ASSERT_TRUE((*db)->Commit().ok());
  auto index = PoseIndex::Open(**db);
  ASSERT_TRUE(index.ok()) << index.status().ToString();
  const std::vector<std::string> left = LeftOut(**index);
  ASSERT_EQ(left.size(), 2u);
  EXPECT_NE(left[0].find("walk_1: " + path + ": section features/"), std::string::npos) << left[0];
  EXPECT_NE(left[0].find("the features of motion 'walk_1' are stale (offset 16: 437 frames, the "
                         "motion has 659; run mocapdb features"),
            std::string::npos)
      << left[0];
  EXPECT_NE(left[1].find("the features of motion 'walk_2' are stale (offset 48: computed for "
                         "other poses than the motion's (it was replaced since); run mocapdb "
                         "features"),
            std::string::npos)
      << left[1];
  EXPECT_EQ(MatchedKeys(**index, Key(0)), (std::vector<std::string>{Key(0)}));

  // Staging the features again in a replacing commit makes them current.
  ASSERT_TRUE(StageMotionFeatures(db->get(), Key(2), same_length, FeatureSchema::Default()).ok());
  ASSERT_TRUE((*db)->Commit().ok());
  index = PoseIndex::Open(**db);
  ASSERT_TRUE(index.ok()) << index.status().ToString();
  ASSERT_EQ(LeftOut(**index).size(), 1u);
  EXPECT_EQ(MatchedKeys(**index, Key(0)), (std::vector<std::string>{Key(0), Key(2)}));
}

TEST(PoseDatabase, RelayoutAndCompressionKeepTheFeaturesCurrent) {
  TempDir dir;
  const std::string path = (dir / "relayout.mocap").string();
  PutWithFeatures(path, 0, 3);
  auto db = Database::Open(path, {.read_only = false});
  ASSERT_TRUE(db.ok());
  ASSERT_TRUE((*db)->Relayout(Key(0), Layout{AccessMode::kByFrame, 64}).ok());
  Layout zstd;
  zstd.compression = Compression::kZstd;
  ASSERT_TRUE((*db)->Relayout(Key(1), zstd).ok());
  ASSERT_TRUE((*db)->Commit().ok());
  ASSERT_TRUE((*db)->Compact().ok());
  auto index = PoseIndex::Open(**db);
  ASSERT_TRUE(index.ok()) << index.status().ToString();
  EXPECT_TRUE(LeftOut(**index).empty()) << LeftOut(**index)[0];
  EXPECT_EQ((*index)->motion_count(), 3u);
}

TEST(PoseDatabase, DamagedFeatureBytesInTheFileAreAnError) {
  TempDir dir;
  const std::string path = (dir / "damaged.mocap").string();
  PutWithFeatures(path, 0, 2);
  std::string bytes = testing::ReadFileOrDie(path);
  size_t at = bytes.find("MCDBFEAT");
  ASSERT_NE(at, std::string::npos);
  bytes[at + 64 + 8 + 16 * 27 + 4 * 27 * 10 + 1] ^= 0x10;  // a value of frame 10
  testing::WriteFileOrDie(path, bytes);
  auto db = Database::Open(path);
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  auto index = PoseIndex::Open(**db);
  ASSERT_FALSE(index.ok());
  EXPECT_TRUE(index.status().IsCorruption()) << index.status().ToString();
  EXPECT_NE(index.status().message().find("features/"), std::string_view::npos)
      << index.status().message();
}

TEST(PoseDatabase, WithoutASchemaThereIsNoIndex) {
  TempDir dir;
  const std::string path = (dir / "none.mocap").string();
  {
    auto db = Database::Open(path, {.read_only = false, .create_if_missing = true});
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE((*db)->Put("a", MotionOf(0), Layout{}).ok());
    ASSERT_TRUE((*db)->Commit().ok());
  }
  auto db = Database::Open(path);
  ASSERT_TRUE(db.ok());
  auto index = PoseIndex::Open(**db);
  ASSERT_FALSE(index.ok());
  EXPECT_TRUE(index.status().IsNotFound());
  EXPECT_NE(index.status().message().find("no features (run mocapdb features"),
            std::string_view::npos);
}

}  // namespace
}  // namespace mocapdb
