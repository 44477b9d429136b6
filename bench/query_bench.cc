// PhaseQuery over the compiled phase index, and building the index from EAF.
// One thread, warm (the index is in memory; the Database's map is touched
// before timing).
//
// Workloads and targets:
//   BM_Table1Eager/<q>        the nine Table 1 queries over the cmu06 ELAN
//                             annotations in a Database, all hits materialized
//                             (one condition < 5 us, two conditions < 20 us)
//   BM_Table1LazyFirst/<q>    open a cursor and take its first hit (< 1 us)
//   BM_ParseQuery             parsing and checking a two-condition query
//   BM_GeneratedEager/<q>     1,000,000 phases over 10,000 motions (generated
//                             below), a two-condition query of ~1,000 hits (< 1 ms)
//   BM_GeneratedLazyFirst/<q> the same, first hit only
//   BM_OpenGeneratedIndex     checking the 1M-phase index on open (checksum and
//                             every invariant of spec/phase-index.md)
//   BM_BuildFromElan/<corpus> parse EAF text (in memory) and build the index
//                             bytes, in EAF bytes per second (>= 50 MB/s)
//   BM_ReadElan/<corpus>      the parse alone
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "annotation/elan_reader.h"
#include "bench/baselines/generated_phases.h"
#include "bench/baselines/harness.h"
#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/annotation_import.h"
#include "mocapdb/database.h"
#include "mocapdb/motion_keys.h"
#include "mocapdb/phase_query.h"
#include "query/phase_index_builder.h"

namespace {

using namespace mocapdb;  // NOLINT: a benchmark program

// Built by appending: "s" + std::to_string(n) trips a GCC 12 -Wrestrict false positive.
std::string Numbered(const char* prefix, uint64_t n) {
  std::string name = prefix;
  name += std::to_string(n);
  return name;
}

std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

const char* const kTable1[] = {
    "Dribble=ForwardD",  "Dribble=ForwardD & Hand=Rhand",  "Dribble=ForwardD & Hand=Lhand",
    "Dribble=BackwardD", "Dribble=BackwardD & Hand=Rhand", "Dribble=BackwardD & Hand=Lhand",
    "Dribble=StillD",    "Dribble=StillD & Hand=Rhand",    "Dribble=StillD & Hand=Lhand",
};

// The cmu06 ELAN annotations imported into a Database in a temporary folder,
// opened read-only as a user would.
struct Cmu06 {
  std::filesystem::path folder;
  std::unique_ptr<Database> db;
  PhaseIndex index;
  bool ok = false;

  Cmu06() {
    folder = std::filesystem::temp_directory_path() /
             Numbered("mocapdb-query-bench-", std::random_device()());
    std::filesystem::create_directories(folder);
    const std::string path = (folder / "cmu06.mocap").string();
    std::vector<std::pair<std::string, Annotations>> motions;
    std::error_code error;
    const auto eaf = mocapdb::bench::SharedDataDir() / "annotations/cmu06/eaf";
    if (!std::filesystem::is_directory(eaf, error)) return;
    for (const auto& entry : std::filesystem::directory_iterator(eaf)) {
      if (entry.path().extension() != ".eaf") continue;
      auto annotations = ReadAnnotationFile(entry.path());
      if (!annotations.ok()) return;
      motions.emplace_back(MotionKeyFor(entry.path(), {}, {}), std::move(*annotations));
    }
    {
      auto writer = Database::Open(path, {.read_only = false, .create_if_missing = true});
      if (!writer.ok() || !StagePhases(writer->get(), motions).ok() || !(*writer)->Commit().ok()) {
        return;
      }
    }
    auto reader = Database::Open(path);
    if (!reader.ok()) return;
    db = std::move(*reader);
    auto opened = PhaseIndex::Open(*db);
    if (!opened.ok()) return;
    index = *opened;
    ok = true;
  }
  ~Cmu06() {
    db.reset();
    std::error_code error;
    std::filesystem::remove_all(folder, error);
  }
};

Cmu06& Cmu06Data() {
  static Cmu06 data;
  return data;
}

// 10,000 motions x 100 phases (bench/baselines/generated_phases.h), built
// straight into an index.
struct Generated {
  std::vector<std::byte> bytes;
  PhaseIndex index;

  Generated() {
    PhaseIndexBuilder builder;
    for (const bench::GeneratedMotion& motion : bench::GeneratePhaseCorpus(10000)) {
      for (const AnnotatedPhase& phase : motion.annotations.phases) builder.Add(motion.key, phase);
    }
    bytes = builder.Build();
    index = *PhaseIndex::FromBytes(bytes);
  }
};

const Generated& GeneratedData() {
  static const Generated data;
  return data;
}

PhaseQuery ParseOrDie(const std::string& text, const PhaseIndex& index) {
  auto query = PhaseQuery::Parse(text, index);
  if (!query.ok()) {
    std::fprintf(stderr, "%s\n", query.status().ToString().c_str());
    std::abort();
  }
  return *query;
}

void EagerOver(benchmark::State& state, const PhaseIndex& index, const std::string& text) {
  const PhaseQuery query = ParseOrDie(text, index);
  size_t hits = 0;
  for (auto _ : state) {
    auto result = Evaluate(index, query);
    hits = result->size();
    benchmark::DoNotOptimize(result->data());
  }
  state.counters["hits"] = static_cast<double>(hits);
  state.SetLabel(text);
}

void LazyFirstOver(benchmark::State& state, const PhaseIndex& index, const std::string& text) {
  const PhaseQuery query = ParseOrDie(text, index);
  QueryHit hit;
  for (auto _ : state) {
    auto cursor = QueryCursor::Open(index, query);
    const bool found = cursor->Next(&hit);
    benchmark::DoNotOptimize(found);
    benchmark::DoNotOptimize(hit.start_ms);
  }
  state.SetLabel(text);
}

void BM_Table1Eager(benchmark::State& state) {
  Cmu06& data = Cmu06Data();
  if (!data.ok) return state.SkipWithError("../shared/data/annotations/cmu06 is absent");
  EagerOver(state, data.index, kTable1[state.range(0)]);
}
BENCHMARK(BM_Table1Eager)->DenseRange(0, 8);

void BM_Table1LazyFirst(benchmark::State& state) {
  Cmu06& data = Cmu06Data();
  if (!data.ok) return state.SkipWithError("../shared/data/annotations/cmu06 is absent");
  LazyFirstOver(state, data.index, kTable1[state.range(0)]);
}
BENCHMARK(BM_Table1LazyFirst)->DenseRange(0, 8);

void BM_ParseQuery(benchmark::State& state) {
  Cmu06& data = Cmu06Data();
  if (!data.ok) return state.SkipWithError("../shared/data/annotations/cmu06 is absent");
  for (auto _ : state) {
    auto query = PhaseQuery::Parse("Dribble=ForwardD & Hand=Rhand", data.index);
    benchmark::DoNotOptimize(query.ok());
  }
}
BENCHMARK(BM_ParseQuery);

const char* const kGeneratedQueries[] = {
    "Action=Shoot & Hand=Lhand",    // ~1,000 hits: the target workload
    "Dribble=StillD & Hand=Lhand",  // both frequent: ~27,000 hits
    "Action=Shoot then[<=0ms] Action=Shoot",
};

void BM_GeneratedEager(benchmark::State& state) {
  const Generated& data = GeneratedData();
  EagerOver(state, data.index, kGeneratedQueries[state.range(0)]);
  state.counters["phases"] = static_cast<double>(data.index.interval_count());
}
BENCHMARK(BM_GeneratedEager)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

void BM_GeneratedLazyFirst(benchmark::State& state) {
  LazyFirstOver(state, GeneratedData().index, kGeneratedQueries[state.range(0)]);
}
BENCHMARK(BM_GeneratedLazyFirst)->DenseRange(0, 2);

void BM_OpenGeneratedIndex(benchmark::State& state) {
  const Generated& data = GeneratedData();
  for (auto _ : state) {
    auto index = PhaseIndex::FromBytes(data.bytes);
    benchmark::DoNotOptimize(index.ok());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * data.bytes.size()));
}
BENCHMARK(BM_OpenGeneratedIndex)->Unit(benchmark::kMillisecond);

// EAF texts: "sample" is pympi's 3.0 sample (the largest real file), "cmu06"
// the 14 small files, "synthetic" generated 120 s annotations.
const std::vector<std::string>& ElanCorpus(int which) {
  static const std::vector<std::string> sample = {
      Slurp(mocapdb::bench::SharedDataDir() / "eaf/sample_3.0.eaf")};
  static const std::vector<std::string> cmu06 = [] {
    std::vector<std::string> texts;
    std::error_code error;
    const auto dir = mocapdb::bench::SharedDataDir() / "annotations/cmu06/eaf";
    if (!std::filesystem::is_directory(dir, error)) return texts;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() == ".eaf") texts.push_back(Slurp(entry.path()));
    }
    return texts;
  }();
  static const std::vector<std::string> synthetic = [] {
    std::vector<std::string> texts;
    for (uint64_t seed = 1; seed <= 8; ++seed) {
      texts.push_back(synth::GenerateElan(Numbered("s", seed), 14400, 1.0 / 120, seed));
    }
    return texts;
  }();
  return which == 0 ? sample : which == 1 ? cmu06 : synthetic;
}

const char* const kCorpusNames[] = {"sample_3.0", "cmu06", "synthetic"};

void ElanOver(benchmark::State& state, bool build) {
  const std::vector<std::string>& texts = ElanCorpus(static_cast<int>(state.range(0)));
  if (texts.empty() || texts[0].empty()) return state.SkipWithError("EAF corpus absent");
  size_t bytes = 0, phases = 0;
  for (const std::string& text : texts) bytes += text.size();
  for (auto _ : state) {
    PhaseIndexBuilder builder;
    phases = 0;
    for (size_t i = 0; i < texts.size(); ++i) {
      auto doc = ReadElan(texts[i], "bench.eaf");
      if (!doc.ok()) return state.SkipWithError(doc.status().ToString().c_str());
      phases += doc->annotations.phases.size();
      if (!build) continue;
      const std::string key = Numbered("m", i);
      for (const AnnotatedPhase& phase : doc->annotations.phases) builder.Add(key, phase);
    }
    if (build) {
      std::vector<std::byte> index = builder.Build();
      benchmark::DoNotOptimize(index.data());
    }
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
  state.counters["phases"] = static_cast<double>(phases);
  state.SetLabel(kCorpusNames[state.range(0)]);
}

void BM_BuildFromElan(benchmark::State& state) { ElanOver(state, true); }
BENCHMARK(BM_BuildFromElan)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

void BM_ReadElan(benchmark::State& state) { ElanOver(state, false); }
BENCHMARK(BM_ReadElan)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
