// Selection speed: the DTW kernel against the textbook reference, and the
// paper's Table 1 end to end (query, selection, get of the chosen frames).
//
//   BM_Dtw/fast/10x10x38            exact DTW per candidate, no bound (the target: < 5 us)
//   BM_Dtw/fast-abandon/10x10x38    the same with the threshold at the median distance
//   BM_Dtw/naive/10x10x38           ReferenceDtw: double, std::atan2, whole matrix
//   BM_Table1/<layout>/<query>      PhaseQuery::Parse + lazy cursor + Algorithm 1 (first)
//                                   + Database::ReadMotion of the chosen segment (< 100 us),
//                                   motions stored ByFrame:10 and FullAccess
//
// Table 1 runs on ../shared/data (bvh/cmu-iclone/006 and annotations/cmu06/eaf)
// when present, otherwise on a generated corpus of the same shape (14 motions,
// synthetic ELAN files); the counters say which. The speed-up of the fast DTW
// over the naive one is printed after the run.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/annotation_import.h"
#include "mocapdb/bvh_reader.h"
#include "mocapdb/candidate_source.h"
#include "mocapdb/database.h"
#include "mocapdb/dtw.h"
#include "mocapdb/motion_keys.h"
#include "mocapdb/motion_store.h"
#include "mocapdb/phase_query.h"
#include "mocapdb/selector.h"

namespace mocapdb {
namespace {

constexpr uint32_t kWindow = 10;
constexpr uint32_t kJoints = 38;
constexpr uint32_t kCandidates = 64;
Layout db_layout;  // the layout Import puts motions in

// --- DTW kernel --------------------------------------------------------------

struct DtwInputs {
  MotionWindow query;
  std::vector<MotionWindow> candidates;
  std::vector<float> weights;
  double median = 0.0;
};

const DtwInputs& Inputs() {
  static const DtwInputs inputs = [] {
    DtwInputs in;
    auto skeleton = synth::SkeletonWithJoints(kJoints);
    FrameMetric metric = FrameMetric::AllJoints(kJoints);
    Motion current = synth::GenerateMotion(skeleton, 200, 1);
    in.query.Fill(current, FrameRange{190, 200}, metric);
    for (uint32_t i = 0; i < kCandidates; ++i) {
      Motion motion = synth::GenerateMotion(skeleton, 400, 100 + i);
      MotionWindow window;
      window.Fill(motion, FrameRange{i * 5, i * 5 + kWindow}, metric);
      in.candidates.push_back(std::move(window));
    }
    in.weights.assign(metric.weights().begin(), metric.weights().end());
    std::vector<double> distances;
    for (const MotionWindow& c : in.candidates) {
      distances.push_back(ReferenceDtw(in.query, c, in.weights));
    }
    std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
    in.median = distances[distances.size() / 2];
    return in;
  }();
  return inputs;
}

void BM_DtwFast(benchmark::State& state, bool abandon) {
  const DtwInputs& in = Inputs();
  DtwComputer dtw;
  double bound = abandon ? in.median : std::numeric_limits<double>::infinity();
  size_t i = 0, abandoned = 0;
  for (auto _ : state) {
    DtwResult result = dtw.Run(in.query, in.candidates[i++ % kCandidates], in.weights, {}, bound);
    abandoned += result.abandoned;
    benchmark::DoNotOptimize(result);
  }
  state.counters["abandoned"] =
      benchmark::Counter(static_cast<double>(abandoned) / state.iterations());
  state.SetItemsProcessed(state.iterations());
}

void BM_DtwNaive(benchmark::State& state) {
  const DtwInputs& in = Inputs();
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ReferenceDtw(in.query, in.candidates[i++ % kCandidates], in.weights));
  }
  state.SetItemsProcessed(state.iterations());
}

// --- Table 1 end to end ------------------------------------------------------

const char* const kTable1[] = {
    "Dribble=ForwardD",  "Dribble=ForwardD & Hand=Rhand",  "Dribble=ForwardD & Hand=Lhand",
    "Dribble=BackwardD", "Dribble=BackwardD & Hand=Rhand", "Dribble=BackwardD & Hand=Lhand",
    "Dribble=StillD",    "Dribble=StillD & Hand=Rhand",    "Dribble=StillD & Hand=Lhand",
};

struct Corpus {
  std::unique_ptr<Database> db;
  bool real = false;
  std::string current_key;
  uint32_t current_end = 0;
};

Status Import(Database* db, bool* real) {
  std::filesystem::path data = MOCAPDB_SHARED_DATA;
  if (const char* env = std::getenv("MOCAPDB_DATA")) data = env;
  std::vector<std::pair<std::string, Annotations>> phases;
  *real = std::filesystem::exists(data / "annotations/cmu06/eaf");
  if (*real) {
    for (const auto& entry : std::filesystem::directory_iterator(data / "bvh/cmu-iclone/006")) {
      if (entry.path().extension() != ".bvh") continue;
      MOCAPDB_ASSIGN_OR_RETURN(BvhDocument document, ReadBvhFile(entry.path().string()));
      MOCAPDB_RETURN_IF_ERROR(db->Put(entry.path().stem().string(), document.motion, db_layout));
    }
    for (const auto& entry : std::filesystem::directory_iterator(data / "annotations/cmu06/eaf")) {
      MOCAPDB_ASSIGN_OR_RETURN(Annotations annotations, ReadAnnotationFile(entry.path()));
      phases.emplace_back(MotionKeyFor(entry.path(), {}, {}), std::move(annotations));
    }
  } else {
    auto dir = std::filesystem::temp_directory_path();
    for (int i = 1; i <= 14; ++i) {
      std::string key = std::string(i < 10 ? "006_0" : "006_") + std::to_string(i);
      Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 600, i);
      MOCAPDB_RETURN_IF_ERROR(db->Put(key, motion, db_layout));
      auto eaf = dir / ("mocapdb-select-bench-" + key + ".eaf");
      std::FILE* file = std::fopen(eaf.string().c_str(), "wb");
      if (file == nullptr) return Status::IOError(eaf.string() + ": cannot write");
      std::string text = synth::GenerateElan(key, 600, motion.frame_time, i);
      std::fwrite(text.data(), 1, text.size(), file);
      std::fclose(file);
      auto annotations = ReadAnnotationFile(eaf);
      std::filesystem::remove(eaf);
      if (!annotations.ok()) return annotations.status();
      phases.emplace_back(key, std::move(*annotations));
    }
  }
  MOCAPDB_RETURN_IF_ERROR(StagePhases(db, phases));
  return db->Commit();
}

Status Build(const std::string& layout_name, Corpus* corpus) {
  auto dir = std::filesystem::temp_directory_path() / "mocapdb-select-bench";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / (layout_name + ".mocap")).string();
  std::filesystem::remove(path);
  MOCAPDB_ASSIGN_OR_RETURN(Layout layout, ParseAccessMode(layout_name));
  {
    MOCAPDB_ASSIGN_OR_RETURN(auto db,
                             Database::Open(path, {.read_only = false, .create_if_missing = true}));
    db_layout = layout;
    MOCAPDB_RETURN_IF_ERROR(Import(db.get(), &corpus->real));
  }
  MOCAPDB_ASSIGN_OR_RETURN(corpus->db, Database::Open(path));
  // The current motion ends where the first forward dribble ends.
  MOCAPDB_ASSIGN_OR_RETURN(PhaseIndex index, PhaseIndex::Open(*corpus->db));
  MOCAPDB_ASSIGN_OR_RETURN(PhaseQuery forward, PhaseQuery::Parse("Dribble=ForwardD", index));
  MOCAPDB_ASSIGN_OR_RETURN(std::vector<QueryHit> hits, Evaluate(index, forward, 1));
  if (hits.empty() || !hits[0].end_frame) return Status::NotFound("no ForwardD phase with frames");
  corpus->current_key = std::string(hits[0].key);
  corpus->current_end = *hits[0].end_frame;
  return Status::Ok();
}

Corpus& TheCorpus(const std::string& layout) {
  static std::map<std::string, Corpus> corpora;
  auto it = corpora.find(layout);
  if (it != corpora.end()) return it->second;
  Corpus& corpus = corpora[layout];
  if (Status built = Build(layout, &corpus); !built.ok()) {
    std::fprintf(stderr, "select_bench: %s\n", built.ToString().c_str());
    std::exit(1);
  }
  return corpus;
}

Result<SelectionReport> RunQuery(const PhaseIndex& index, const char* text, Selector* selector,
                                 double* setup_us) {
  auto start = std::chrono::steady_clock::now();
  MOCAPDB_ASSIGN_OR_RETURN(PhaseQuery query, PhaseQuery::Parse(text, index));
  MOCAPDB_ASSIGN_OR_RETURN(QueryCursor cursor, QueryCursor::Open(index, query));
  QueryCandidateSource source(std::move(cursor));
  *setup_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return selector->Select(&source);
}

// One of Table 1's rows end to end: parse, lazy cursor, Algorithm 1 (`first`)
// and the get of the chosen segment. The threshold is the 25th percentile of
// the query's own candidate distances (the paper's is "experimentally fixed"),
// so that `first` tries a few candidates, as in the paper's iterations column.
void BM_Table1(benchmark::State& state, const std::string& layout, const char* text) {
  Corpus& corpus = TheCorpus(layout);
  auto index = PhaseIndex::Open(*corpus.db);
  auto current = corpus.db->Find(corpus.current_key);
  if (!index.ok() || !current.ok()) {
    state.SkipWithError("setup failed");
    return;
  }
  FrameMetric metric = FrameMetric::AllJoints(current->joint_count());
  DatabaseMotionStore store(*corpus.db);
  double setup_us = 0;
  SelectOptions all;
  all.mode = SelectMode::kKBest;
  all.k = 1u << 20;
  all.fetch_frames = false;
  auto ranking = Selector::Create(&store, all);
  if (!ranking.ok() || !ranking->SetCurrent(*current, corpus.current_end, metric).ok()) {
    state.SkipWithError("setup failed");
    return;
  }
  auto ranked = RunQuery(*index, text, &*ranking, &setup_us);
  if (!ranked.ok() || ranked->choices.empty()) {
    state.SkipWithError("no candidates");
    return;
  }
  SelectOptions options;
  options.window = kWindow;
  options.threshold = ranked->choices[ranked->choices.size() / 4].distance * (1 + 1e-9);
  auto selector = Selector::Create(&store, options);
  if (!selector.ok() || !selector->SetCurrent(*current, corpus.current_end, metric).ok()) {
    state.SkipWithError("setup failed");
    return;
  }
  double iterations = 0, query_us = 0, dtw_us = 0, get_us = 0, frames = 0;
  for (auto _ : state) {
    auto report = RunQuery(*index, text, &*selector, &setup_us);
    if (!report.ok() || report->choices.empty()) {
      state.SkipWithError("no choice");
      return;
    }
    iterations += report->iterations;
    query_us += setup_us + report->times.query_us;
    dtw_us += report->times.dtw_us;
    get_us += report->times.get_us;
    frames += report->choices[0].frames.frame_count;
    benchmark::DoNotOptimize(report->choices[0].frames.rotations.data());
  }
  double n = static_cast<double>(state.iterations());
  state.counters["results"] = static_cast<double>(ranked->iterations);
  state.counters["iterations"] = iterations / n;
  state.counters["query_us"] = query_us / n;
  state.counters["dtw_us"] = dtw_us / n;
  state.counters["get_us"] = get_us / n;
  state.counters["frames_got"] = frames / n;
  state.counters["joints"] = current->joint_count();
  state.counters["real_data"] = corpus.real ? 1 : 0;
}

// Prints the fast/naive speed-up after the console output.
class SpeedupReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) times_[run.benchmark_name()] = run.GetAdjustedRealTime();
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    auto fast = times_.find("BM_Dtw/fast/10x10x38");
    auto naive = times_.find("BM_Dtw/naive/10x10x38");
    if (fast != times_.end() && naive != times_.end() && fast->second > 0) {
      std::printf("DTW 10x10x%u speed-up, fast over naive: %.1fx\n", kJoints,
                  naive->second / fast->second);
    }
  }

 private:
  std::map<std::string, double> times_;
};

}  // namespace
}  // namespace mocapdb

int main(int argc, char** argv) {
  using namespace mocapdb;
  benchmark::RegisterBenchmark("BM_Dtw/fast/10x10x38", BM_DtwFast, false);
  benchmark::RegisterBenchmark("BM_Dtw/fast-abandon/10x10x38", BM_DtwFast, true);
  benchmark::RegisterBenchmark("BM_Dtw/naive/10x10x38", BM_DtwNaive);
  for (std::string layout : {"frame:10", "full"}) {
    for (const char* text : kTable1) {
      benchmark::RegisterBenchmark(("BM_Table1/" + layout + "/" + text).c_str(), BM_Table1, layout,
                                   text)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  benchmark::Initialize(&argc, argv);
  SpeedupReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
