// Selection through a real Database and phase index: views for uncompressed
// motions, Get for compressed ones, in every access mode, all giving the
// answer of the same selection over in-memory motions.
#include <gtest/gtest.h>

#include <cctype>
#include <memory>
#include <vector>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/annotation_import.h"
#include "mocapdb/candidate_source.h"
#include "mocapdb/database.h"
#include "mocapdb/motion_store.h"
#include "mocapdb/phase_query.h"
#include "mocapdb/selector.h"
#include "tests/support/memory_store_support.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::InMemoryMotionStore;
using testing::TempDir;
using testing::VectorCandidateSource;

constexpr int kMotions = 8;

std::string KeyOf(int i) {
  std::string key = "synth_";
  key += std::to_string(i);
  return key;
}

class DatabaseSelection : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    Layout layout;
    std::string spec = GetParam();
    size_t plus = spec.find('+');
    auto mode = ParseAccessMode(spec.substr(0, plus));
    ASSERT_TRUE(mode.ok()) << mode.status().ToString();
    layout = *mode;
    if (plus != std::string::npos) {
      ASSERT_TRUE(ParseCompression(spec.substr(plus + 1), &layout).ok());
    }
    compressed_ = layout.compression != Compression::kNone;

    path_ = (dir_ / "corpus.mocap").string();
    auto db = Database::Open(path_, {.read_only = false, .create_if_missing = true});
    ASSERT_TRUE(db.ok()) << db.status().ToString();
    std::vector<std::pair<std::string, Annotations>> phases;
    for (int i = 0; i < kMotions; ++i) {
      Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 900, 50 + i);
      ASSERT_TRUE((*db)->Put(KeyOf(i), motion, layout).ok());
      auto eaf = dir_ / (KeyOf(i) + ".eaf");
      testing::WriteFileOrDie(eaf, synth::GenerateElan(KeyOf(i), 900, motion.frame_time, 50 + i));
      auto annotations = ReadAnnotationFile(eaf);
      ASSERT_TRUE(annotations.ok()) << annotations.status().ToString();
      phases.emplace_back(KeyOf(i), std::move(*annotations));
      memory_.Add(KeyOf(i), std::move(motion));
    }
    ASSERT_TRUE(StagePhases(db->get(), phases).ok());
    ASSERT_TRUE((*db)->Commit().ok());
  }

  TempDir dir_;
  std::string path_;
  bool compressed_ = false;
  InMemoryMotionStore memory_;
};

TEST_P(DatabaseSelection, AgreesWithTheSameSelectionInMemory) {
  auto db = Database::Open(path_);
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  auto index = PhaseIndex::Open(**db);
  ASSERT_TRUE(index.ok()) << index.status().ToString();
  auto query = PhaseQuery::Parse("Dribble=ForwardD & Hand=Rhand", *index);
  ASSERT_TRUE(query.ok()) << query.status().ToString();
  auto hits = Evaluate(*index, *query);
  ASSERT_TRUE(hits.ok());
  ASSERT_GT(hits->size(), 5u);
  std::vector<VectorCandidateSource::Item> items;
  for (const QueryHit& hit : *hits) {
    ASSERT_TRUE(hit.start_frame.has_value());
    items.push_back({std::string(hit.key), *hit.start_frame, hit.end_frame});
  }

  for (SelectMode mode : {SelectMode::kFirst, SelectMode::kBest, SelectMode::kKBest}) {
    SelectOptions options;
    options.mode = mode;
    options.k = 3;
    options.threshold = 40.0;
    DatabaseMotionStore store(**db);
    auto on_disk = Selector::Create(&store, options);
    auto in_memory = Selector::Create(&memory_, options);
    ASSERT_TRUE(on_disk.ok() && in_memory.ok());
    auto current = (*db)->Find(KeyOf(0));
    ASSERT_TRUE(current.ok());
    ASSERT_TRUE(on_disk->SetCurrent(*current, 450, FrameMetric::AllJoints(31)).ok());
    auto memory_current = memory_.Find(KeyOf(0));
    ASSERT_TRUE(in_memory->SetCurrent(*memory_current, 450, FrameMetric::AllJoints(31)).ok());

    auto cursor = QueryCursor::Open(*index, *query);
    ASSERT_TRUE(cursor.ok());
    QueryCandidateSource lazy(std::move(cursor).value());
    VectorCandidateSource listed(items);
    auto a = on_disk->Select(&lazy);
    auto b = in_memory->Select(&listed);
    ASSERT_TRUE(a.ok()) << a.status().ToString();
    ASSERT_TRUE(b.ok()) << b.status().ToString();
    EXPECT_EQ(a->iterations, b->iterations);
    ASSERT_EQ(a->choices.size(), b->choices.size());
    for (size_t i = 0; i < a->choices.size(); ++i) {
      EXPECT_EQ(a->choices[i].key, b->choices[i].key);
      EXPECT_EQ(a->choices[i].start_frame, b->choices[i].start_frame);
      EXPECT_EQ(a->choices[i].end_frame, b->choices[i].end_frame);
      EXPECT_EQ(a->choices[i].distance, b->choices[i].distance) << "the same floats, the same sums";
      EXPECT_EQ(a->choices[i].frames.rotations, b->choices[i].frames.rotations);
      EXPECT_EQ(a->choices[i].frames.translations, b->choices[i].frames.translations);
    }
    EXPECT_EQ(store.viewed_windows() > 0, !compressed_);
    EXPECT_EQ(store.copied_windows() > 0, compressed_);
  }
}

INSTANTIATE_TEST_SUITE_P(Layouts, DatabaseSelection,
                         ::testing::Values("full", "frame:7", "joint", "joint-frame:4", "full+zstd",
                                           "joint-frame:16+zstd"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace mocapdb
