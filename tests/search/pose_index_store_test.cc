// The stored pose index (spec/features.md section 7): on a database of many
// rigs it searches exactly as an index built from the features; StagePoseIndex
// re-reads only the motions that changed; a stale one is not used (Open builds
// and says why); damaged metadata is Corruption naming the file and section,
// damaged rows are found by Check and replaced by RepairPoseIndex.
#include "mocapdb/pose_index_store.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/database.h"
#include "mocapdb/feature_store.h"
#include "mocapdb/pose_index.h"
#include "tests/test_support.h"

// A namespace of its own: under the unity build pose_database_test.cc's
// helpers of the same names share the translation unit.
namespace mocapdb::pose_index_store_test {
namespace {

using testing::TempDir;

std::string Key(int i) { return "motion_" + std::to_string(i); }

// Motion i on one of the generated rigs of every naming style, in turn.
Motion MotionOf(int i, uint64_t seed = 0) {
  const synth::RigNaming naming = synth::kAllRigNamings[i % std::size(synth::kAllRigNamings)];
  return synth::GenerateMotion(synth::NamedRigSkeleton(naming), 300 + 41 * i, 900 + i + seed);
}

std::unique_ptr<Database> OpenWriter(const std::string& path) {
  auto db = Database::Open(path, {.read_only = false, .create_if_missing = true});
  EXPECT_TRUE(db.ok()) << db.status().ToString();
  return db.ok() ? std::move(*db) : nullptr;
}

// Puts motions [from, to) with their features, in one commit.
void PutWithFeatures(Database* db, int from, int to, uint64_t seed = 0) {
  ASSERT_TRUE(StageFeatureSchema(db, FeatureSchema::Default()).ok());
  for (int i = from; i < to; ++i) {
    Motion motion = MotionOf(i, seed);
    ASSERT_TRUE(db->Put(Key(i), motion, Layout{}, /*replace=*/true).ok());
    Status staged = StageMotionFeatures(db, Key(i), motion, FeatureSchema::Default());
    ASSERT_TRUE(staged.ok()) << staged.ToString();
  }
  ASSERT_TRUE(db->Commit().ok());
}

PoseIndexRebuild StageAndCommit(Database* db) {
  auto rebuild = StagePoseIndex(db);
  EXPECT_TRUE(rebuild.ok()) << rebuild.status().ToString();
  EXPECT_TRUE(db->Commit().ok());
  return rebuild.ok() ? *rebuild : PoseIndexRebuild{};
}

std::unique_ptr<PoseIndex> OpenIndex(const Database& db) {
  auto index = PoseIndex::Open(db);
  EXPECT_TRUE(index.ok()) << index.status().ToString();
  return index.ok() ? std::move(*index) : nullptr;
}

// Both indexes give the same statistics, rows and answers, bit for bit, and
// every motion of `keys` is found through `stored` from its own frames.
void ExpectSameIndex(const PoseIndex& stored, const PoseIndex& fresh,
                     const std::vector<std::string>& keys) {
  ASSERT_EQ(stored.frame_count(), fresh.frame_count());
  ASSERT_EQ(stored.motion_count(), fresh.motion_count());
  ASSERT_EQ(stored.left_out().size(), fresh.left_out().size());
  ASSERT_EQ(stored.bound_bytes(), fresh.bound_bytes());
  for (uint32_t d = 0; d < stored.dimensions(); ++d) {
    EXPECT_EQ(stored.mean(d), fresh.mean(d)) << d;
    EXPECT_EQ(stored.scale(d), fresh.scale(d)) << d;
  }
  for (const std::string& key : keys) {
    for (uint32_t frame : {5u, 60u, 150u}) {
      auto q = stored.StoredFeatures(key, frame);
      auto q_fresh = fresh.StoredFeatures(key, frame);
      ASSERT_TRUE(q.ok() && q_fresh.ok()) << key << "@" << frame;
      ASSERT_EQ(*q, *q_fresh) << key << "@" << frame;
      PoseSearchOptions options;
      options.k = 6;
      auto a = stored.Search(*q, options);
      auto b = fresh.Search(*q, options);
      ASSERT_TRUE(a.ok() && b.ok());
      ASSERT_EQ(a->matches.size(), b->matches.size());
      // The frame itself is found at cost 0 through the stored rows and tree.
      EXPECT_EQ(a->matches[0].cost, 0.0f) << key << "@" << frame;
      for (size_t i = 0; i < a->matches.size(); ++i) {
        EXPECT_EQ(a->matches[i].key, b->matches[i].key) << key << " " << i;
        EXPECT_EQ(a->matches[i].frame, b->matches[i].frame) << key << " " << i;
        EXPECT_EQ(a->matches[i].cost, b->matches[i].cost) << key << " " << i;
      }
      auto brute = stored.SearchBruteForce(*q, options);
      ASSERT_TRUE(brute.ok());
      EXPECT_EQ(brute->matches[0].cost, a->matches[0].cost);
    }
  }
}

std::vector<std::string> Keys(int count) {
  std::vector<std::string> keys;
  for (int i = 0; i < count; ++i) keys.push_back(Key(i));
  return keys;
}

// The offset of the stored index in the file's bytes.
size_t IndexOffset(const std::string& bytes) {
  const size_t at = bytes.rfind("MCDBPIDX");
  EXPECT_NE(at, std::string::npos);
  return at;
}

template <typename T>
T LoadAt(const std::string& bytes, size_t at) {
  T value;
  std::memcpy(&value, bytes.data() + at, sizeof value);
  return value;
}

// Where the rows begin, from the header's counts (spec/features.md 7.1).
size_t MetadataEnd(const std::string& bytes) {
  const size_t at = IndexOffset(bytes);
  const uint64_t dims = LoadAt<uint32_t>(bytes, at + 12);
  const uint64_t stride = LoadAt<uint32_t>(bytes, at + 16);
  const uint64_t levels = LoadAt<uint32_t>(bytes, at + 20);
  const uint64_t motions = LoadAt<uint64_t>(bytes, at + 32);
  const uint64_t rows = LoadAt<uint64_t>(bytes, at + 48);
  const uint64_t text = LoadAt<uint64_t>(bytes, at + 56);
  const uint64_t end =
      128 + 56 * motions + 16 * dims + 4 * stride + 8 * levels + 8 * ((rows + 15) / 16) + text;
  return (end + 63) / 64 * 64;
}

TEST(PoseIndexStore, StoredIndexEqualsAFreshlyBuiltOneOnAMixedRigDatabase) {
  TempDir dir;
  const int motions = 2 * static_cast<int>(std::size(synth::kAllRigNamings));
  auto stored_db = OpenWriter((dir / "stored.mocap").string());
  auto fresh_db = OpenWriter((dir / "fresh.mocap").string());
  ASSERT_TRUE(stored_db && fresh_db);
  PutWithFeatures(stored_db.get(), 0, motions);
  PutWithFeatures(fresh_db.get(), 0, motions);
  PoseIndexRebuild rebuild = StageAndCommit(stored_db.get());
  EXPECT_EQ(rebuild.reread.size(), static_cast<size_t>(motions));
  EXPECT_EQ(rebuild.note, "no stored pose index");
  EXPECT_TRUE(rebuild.left_out.empty()) << rebuild.left_out[0].reason;

  auto stored = OpenIndex(*stored_db);
  auto fresh = OpenIndex(*fresh_db);
  ASSERT_TRUE(stored && fresh);
  EXPECT_EQ(stored->open_note(), "");
  EXPECT_EQ(fresh->open_note().rfind("no stored pose index: built from every motion's", 0), 0u)
      << fresh->open_note();
  EXPECT_EQ(stored->motion_count(), static_cast<size_t>(motions));
  ExpectSameIndex(*stored, *fresh, Keys(motions));
}

TEST(PoseIndexStore, LeftOutMotionsAndTheirReasonsAreStored) {
  TempDir dir;
  auto db = OpenWriter((dir / "left.mocap").string());
  ASSERT_TRUE(db);
  PutWithFeatures(db.get(), 0, 3);
  // Too short for the default schema's 1 s of future trajectory.
  Motion shortest = synth::GenerateMotion(synth::CmuLikeSkeleton(), 40, 7);
  ASSERT_TRUE(db->Put("short", shortest, Layout{}).ok());
  ASSERT_TRUE(StageMotionFeatures(db.get(), "short", shortest, FeatureSchema::Default()).ok());
  ASSERT_TRUE(db->Put("bare", MotionOf(4), Layout{}).ok());  // no features staged
  ASSERT_TRUE(db->Commit().ok());
  PoseIndexRebuild rebuild = StageAndCommit(db.get());
  auto expected = MotionsWithoutFeatures(*db);
  ASSERT_TRUE(expected.ok());
  ASSERT_EQ(expected->size(), 2u);
  auto index = OpenIndex(*db);
  ASSERT_TRUE(index);
  EXPECT_EQ(index->open_note(), "");
  ASSERT_EQ(index->left_out().size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(index->left_out()[i].key, (*expected)[i].key);
    EXPECT_EQ(index->left_out()[i].reason, (*expected)[i].reason);
    EXPECT_EQ(rebuild.left_out[i].reason, (*expected)[i].reason);
  }
  auto listed = LeftOutMotions(*db);
  ASSERT_TRUE(listed.ok());
  EXPECT_EQ(listed->size(), 2u);
}

TEST(PoseIndexStore, RebuildReadsAgainOnlyTheMotionsThatChanged) {
  TempDir dir;
  auto db = OpenWriter((dir / "incremental.mocap").string());
  auto scratch = OpenWriter((dir / "scratch.mocap").string());
  ASSERT_TRUE(db && scratch);
  PutWithFeatures(db.get(), 0, 6);
  StageAndCommit(db.get());
  // Motion 2 replaced by another of the same length and rate, motion 6 added.
  PutWithFeatures(db.get(), 2, 3, /*seed=*/77);
  PutWithFeatures(db.get(), 6, 7);

  // Until the index is staged again, Open does not use it, and says why.
  auto stale = OpenIndex(*db);
  ASSERT_TRUE(stale);
  EXPECT_NE(stale->open_note().find("stale"), std::string::npos) << stale->open_note();

  PoseIndexRebuild rebuild = StageAndCommit(db.get());
  EXPECT_EQ(rebuild.reread, (std::vector<std::string>{Key(2), Key(6)}));
  EXPECT_EQ(rebuild.reused, 5u);
  EXPECT_EQ(rebuild.note, "");

  PutWithFeatures(scratch.get(), 0, 2);
  PutWithFeatures(scratch.get(), 2, 3, /*seed=*/77);
  PutWithFeatures(scratch.get(), 3, 7);
  auto stored = OpenIndex(*db);
  auto fresh = OpenIndex(*scratch);
  ASSERT_TRUE(stored && fresh);
  EXPECT_EQ(stored->open_note(), "");
  ExpectSameIndex(*stored, *fresh, Keys(7));
}

TEST(PoseIndexStore, AMotionDeletedOrRelaidOutMakesTheIndexStaleAndCompactKeepsItCurrent) {
  TempDir dir;
  const std::string path = (dir / "moves.mocap").string();
  auto db = OpenWriter(path);
  ASSERT_TRUE(db);
  PutWithFeatures(db.get(), 0, 4);
  StageAndCommit(db.get());
  ASSERT_TRUE(db->Compact().ok());
  EXPECT_EQ(OpenIndex(*db)->open_note(), "");

  ASSERT_TRUE(
      db->Relayout(Key(1), Layout{.mode = AccessMode::kByFrame, .frames_per_block = 10}).ok());
  ASSERT_TRUE(db->Commit().ok());
  EXPECT_NE(OpenIndex(*db)->open_note().find("'motion_1' was replaced or relaid out"),
            std::string::npos);
  PoseIndexRebuild rebuild = StageAndCommit(db.get());
  EXPECT_EQ(rebuild.reread, std::vector<std::string>{Key(1)});

  ASSERT_TRUE(db->Delete(Key(3)).ok());
  ASSERT_TRUE(DeleteMotionFeatures(db.get(), Key(3)).ok());
  ASSERT_TRUE(db->Commit().ok());
  auto after_delete = OpenIndex(*db);
  EXPECT_NE(after_delete->open_note().find("deleted"), std::string::npos)
      << after_delete->open_note();
  EXPECT_EQ(after_delete->motion_count(), 3u);
}

TEST(PoseIndexStore, DamagedMetadataIsCorruptionNamingTheFileAndSection) {
  TempDir dir;
  const std::string path = (dir / "damaged.mocap").string();
  {
    auto db = OpenWriter(path);
    ASSERT_TRUE(db);
    PutWithFeatures(db.get(), 0, 3);
    StageAndCommit(db.get());
  }
  std::string bytes = testing::ReadFileOrDie(path);
  const size_t at = IndexOffset(bytes);
  // A byte of the metadata (past the header, the motion table and the
  // statistics); then the magic.
  for (size_t offset : {size_t{128 + 3 * 56 + 27 * 16 + 32 * 4 + 16}, size_t{2}}) {
    std::string damaged = bytes;
    damaged[at + offset] ^= 0x20;
    testing::WriteFileOrDie(path, damaged);
    auto db = Database::Open(path);
    ASSERT_TRUE(db.ok()) << db.status().ToString();
    auto index = PoseIndex::Open(**db);
    ASSERT_FALSE(index.ok()) << offset;
    EXPECT_TRUE(index.status().IsCorruption()) << index.status().ToString();
    const std::string message(index.status().message());
    EXPECT_NE(message.find(path + ": section features.pose-index: offset "), std::string::npos)
        << message;
    EXPECT_NE(message.find("check --repair rebuilds it"), std::string::npos) << message;
  }
}

TEST(PoseIndexStore, DamagedRowsAreFoundByCheckAndRepairRebuildsTheIndex) {
  TempDir dir;
  const std::string path = (dir / "rows.mocap").string();
  {
    auto db = OpenWriter(path);
    ASSERT_TRUE(db);
    PutWithFeatures(db.get(), 0, 3);
    StageAndCommit(db.get());
  }
  std::string bytes = testing::ReadFileOrDie(path);
  const std::string sound = bytes;
  bytes[IndexOffset(bytes) + MetadataEnd(bytes) + 101] ^= 0x01;  // a row's value
  testing::WriteFileOrDie(path, bytes);
  {
    auto db = Database::Open(path);
    ASSERT_TRUE(db.ok());
    std::vector<std::string> problems;
    EXPECT_TRUE((*db)->Check(&problems).IsCorruption());
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_NE(problems[0].find("'features.pose-index'): checksum mismatch"), std::string::npos)
        << problems[0];
  }
  auto db = OpenWriter(path);
  ASSERT_TRUE(db);
  auto repaired = RepairPoseIndex(db.get());
  ASSERT_TRUE(repaired.ok()) << repaired.status().ToString();
  EXPECT_TRUE(*repaired);
  EXPECT_TRUE(db->Check().ok());
  auto again = RepairPoseIndex(db.get());
  ASSERT_TRUE(again.ok());
  EXPECT_FALSE(*again);  // sound now: nothing to do
  EXPECT_EQ(OpenIndex(*db)->open_note(), "");
}

TEST(PoseIndexStore, StagingRefusesStagedMotionChangesAndALaterCommitIsCheckedByStamps) {
  TempDir dir;
  auto db = OpenWriter((dir / "order.mocap").string());
  ASSERT_TRUE(db);
  PutWithFeatures(db.get(), 0, 3);
  StageAndCommit(db.get());
  ASSERT_TRUE(db->Put(Key(5), MotionOf(5), Layout{}).ok());
  auto refused = StagePoseIndex(db.get());
  ASSERT_FALSE(refused.ok());
  EXPECT_TRUE(refused.status().IsInvalidArgument()) << refused.status().ToString();
  ASSERT_TRUE(db->Commit().ok());
  // Committed after the index: the stamps find the added motion.
  EXPECT_NE(OpenIndex(*db)->open_note().find("'motion_5' was added since"), std::string::npos);
  StageAndCommit(db.get());
  // An unrelated commit after the index: every stamp is checked, and all agree.
  const std::byte note[1] = {std::byte{7}};
  ASSERT_TRUE(db->PutSection("note", note).ok());
  ASSERT_TRUE(db->Commit().ok());
  auto checked = OpenIndex(*db);
  ASSERT_TRUE(checked);
  EXPECT_EQ(checked->open_note(), "");
  EXPECT_EQ(checked->motion_count(), 3u);
  EXPECT_EQ(checked->left_out().size(), 1u);  // motion 5 has no features
}

TEST(PoseIndexStore, ADatabaseWithoutTheSectionStillOpensAndItsFirstStageReadsEveryMotion) {
  TempDir dir;
  auto db = OpenWriter((dir / "old.mocap").string());
  ASSERT_TRUE(db);
  PutWithFeatures(db.get(), 0, 3);
  auto built = OpenIndex(*db);
  ASSERT_TRUE(built);
  EXPECT_EQ(built->motion_count(), 3u);
  EXPECT_NE(built->open_note().find("run mocapdb features"), std::string::npos);
  auto vouched = StoredIndexFingerprints(*db);
  ASSERT_TRUE(vouched.ok());
  EXPECT_TRUE(vouched->empty());
  StageAndCommit(db.get());
  vouched = StoredIndexFingerprints(*db);
  ASSERT_TRUE(vouched.ok());
  EXPECT_EQ(vouched->size(), 3u);
}

}  // namespace
}  // namespace mocapdb::pose_index_store_test
