// The nine queries of the paper's Table 1 over the CMU subject 6 annotations,
// from the ELAN files and, separately, from the ANVIL files, eager and lazy,
// through a real Database.
#include <gtest/gtest.h>

#include <utility>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/annotation_import.h"
#include "mocapdb/database.h"
#include "mocapdb/motion_keys.h"
#include "mocapdb/phase_query.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::FilesUnder;
using testing::TempDir;

const std::pair<const char*, size_t> kTable1[] = {
    {"Dribble=ForwardD", 79},
    {"Dribble=ForwardD & Hand=Rhand", 52},
    {"Dribble=ForwardD & Hand=Lhand", 27},
    {"Dribble=BackwardD", 24},
    {"Dribble=BackwardD & Hand=Rhand", 21},
    {"Dribble=BackwardD & Hand=Lhand", 3},
    {"Dribble=StillD", 26},
    {"Dribble=StillD & Hand=Rhand", 24},
    {"Dribble=StillD & Hand=Lhand", 2},
};

size_t LazyCount(const PhaseIndex& index, const PhaseQuery& query) {
  auto cursor = QueryCursor::Open(index, query);
  EXPECT_TRUE(cursor.ok()) << cursor.status().ToString();
  size_t count = 0;
  QueryHit hit;
  while (cursor.ok() && cursor->Next(&hit)) ++count;
  return count;
}

void ExpectTable1(const PhaseIndex& index) {
  for (const auto& [text, expected] : kTable1) {
    auto query = PhaseQuery::Parse(text, index);
    ASSERT_TRUE(query.ok()) << query.status().ToString();
    auto hits = Evaluate(index, *query);
    ASSERT_TRUE(hits.ok()) << hits.status().ToString();
    EXPECT_EQ(hits->size(), expected) << text << " (eager)";
    EXPECT_EQ(LazyCount(index, *query), expected) << text << " (lazy)";
  }
}

// Imports every file with `extension` under the cmu06 folder into a fresh
// database at `path`, one commit.
void Import(const std::filesystem::path& folder, const std::string& extension,
            const std::string& path) {
  const auto files = FilesUnder(folder, extension);
  ASSERT_EQ(files.size(), 14u);
  std::vector<std::pair<std::string, Annotations>> motions;
  for (const auto& file : files) {
    auto annotations = ReadAnnotationFile(file);
    ASSERT_TRUE(annotations.ok()) << annotations.status().ToString();
    motions.emplace_back(MotionKeyFor(file, {}, {}), std::move(*annotations));
  }
  auto db = Database::Open(path, {.read_only = false, .create_if_missing = true});
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  ASSERT_TRUE(StagePhases(db->get(), motions).ok());
  ASSERT_TRUE((*db)->Commit().ok());
}

class Table1 : public ::testing::TestWithParam<const char*> {};

TEST_P(Table1, CountsMatchThePaper) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  const std::string extension = GetParam();
  TempDir dir;
  const std::string path = (dir / "cmu06.mocap").string();
  Import(data / "annotations/cmu06" / extension.substr(1), extension, path);
  auto db = Database::Open(path);
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  auto index = PhaseIndex::Open(**db);
  ASSERT_TRUE(index.ok()) << index.status().ToString();
  EXPECT_EQ(index->motion_count(), 14u);
  ExpectTable1(*index);
}

INSTANTIATE_TEST_SUITE_P(Formats, Table1, ::testing::Values(".eaf", ".anvil"),
                         [](const auto& info) { return std::string(info.param + 1); });

TEST(Annotate, ReannotatingAMotionReplacesOnlyItsPhases) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  TempDir dir;
  const std::string path = (dir / "cmu06.mocap").string();
  const auto folder = data / "annotations/cmu06/eaf";
  Import(folder, ".eaf", path);
  auto db = Database::Open(path, {.read_only = false});
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  // 006_02's phases are replaced by those of 006_03.
  auto other = ReadAnnotationFile(folder / "006_03.eaf");
  ASSERT_TRUE(other.ok());
  const size_t other_phases = other->phases.size();
  ASSERT_TRUE(StagePhases(db->get(), {{"006_02", *other}}).ok());
  ASSERT_TRUE((*db)->Commit().ok());
  auto index = PhaseIndex::Open(**db);
  ASSERT_TRUE(index.ok()) << index.status().ToString();
  auto query = PhaseQuery::Parse("Dribble=ForwardD & key in (006_03, 006_02)", *index);
  ASSERT_TRUE(query.ok()) << query.status().ToString();
  auto hits = Evaluate(*index, *query);
  ASSERT_TRUE(hits.ok());
  size_t from_02 = 0, from_03 = 0;
  for (const QueryHit& hit : *hits) (hit.key == "006_02" ? from_02 : from_03)++;
  EXPECT_GT(from_03, 0u);
  EXPECT_EQ(from_02, from_03);
  EXPECT_NE(from_02, 10u);  // 006_02 had 10 ForwardD phases
  size_t total = 0;
  for (uint32_t l = 0; l < index->label_count(); ++l) total += index->LabelPhaseCount(l);
  auto original = ReadAnnotationFile(folder / "006_02.eaf");
  ASSERT_TRUE(original.ok());
  size_t all_files = 0;
  for (const auto& file : FilesUnder(folder, ".eaf")) {
    all_files += ReadAnnotationFile(file)->phases.size();
  }
  EXPECT_EQ(total, all_files - original->phases.size() + other_phases);
}

TEST(Annotate, PhasesWithoutRawDataHaveNoFrames) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  TempDir dir;
  const std::string path = (dir / "cmu06.mocap").string();
  Import(data / "annotations/cmu06/eaf", ".eaf", path);
  auto db = Database::Open(path);
  ASSERT_TRUE(db.ok());
  auto index = PhaseIndex::Open(**db);
  ASSERT_TRUE(index.ok());
  auto hits = Evaluate(*index, PhaseQuery::Phase("Dribble", "StillD"));
  ASSERT_TRUE(hits.ok());
  ASSERT_FALSE(hits->empty());
  EXPECT_FALSE(hits->front().start_frame.has_value());
  EXPECT_FALSE(hits->front().end_frame.has_value());
}

TEST(Annotate, FramesComeFromRawDataImportedAfterTheAnnotations) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  TempDir dir;
  const std::string path = (dir / "cmu06.mocap").string();
  Import(data / "annotations/cmu06/eaf", ".eaf", path);
  {
    auto db = Database::Open(path, {.read_only = false});
    ASSERT_TRUE(db.ok()) << db.status().ToString();
    const Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 600, 7, 1.0 / 120);
    ASSERT_TRUE((*db)->Put("006_02", motion, Layout{}).ok());
    ASSERT_TRUE((*db)->Commit().ok());
  }
  auto db = Database::Open(path);
  ASSERT_TRUE(db.ok());
  auto index = PhaseIndex::Open(**db);
  ASSERT_TRUE(index.ok());
  auto hits = Evaluate(*index, PhaseQuery::Phase("Dribble", "ForwardD").InKeys({"006_02"}));
  ASSERT_TRUE(hits.ok());
  ASSERT_EQ(hits->size(), 10u);
  // 150-828 ms at 120 fps: frames [18, 99). 4683-5298 ms runs past the 600
  // frames (5 s) and is clamped; 5298-5850 ms starts after them: no frames.
  EXPECT_EQ((*hits)[0].start_frame, 18u);
  EXPECT_EQ((*hits)[0].end_frame, 99u);
  EXPECT_EQ((*hits)[8].start_frame, 562u);
  EXPECT_EQ((*hits)[8].end_frame, 600u);
  EXPECT_FALSE((*hits)[9].start_frame.has_value());
}

}  // namespace
}  // namespace mocapdb
