// The shared harness of the paper benchmarks: generated datasets, stores built
// on first use, and the timed get loop every engine runs through unchanged.
//
// Naming: BM_<workload>/<engine>/<layout>/<shape>/<part>/<cache>, e.g.
//   BM_Get/bdb-hash-4k/FullAccess/4000x38/all/warm
// with the same workload name for every engine, memcpy (the floor) included.
// Every get benchmark reports bytes_per_second over the bytes it returns.
//
// Not thread-safe: Google Benchmark runs these one at a time on one thread.
#pragma once

#include <benchmark/benchmark.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "bench/baselines/engines.h"
#include "bench/baselines/motion_store.h"
#include "mocapdb/layout.h"
#include "mocapdb/motion.h"

namespace mocapdb::bench {

struct StoredMotion {
  std::string key;
  Motion motion;
};

struct Dataset {
  std::string name;
  std::vector<StoredMotion> motions;

  // Bytes of every motion in PoseBuffer form (rotations and root positions).
  uint64_t PoseBytes() const;
};

// The dataset `name`, made by `make` the first time it is asked for and kept
// for the life of the process.
const Dataset& GetDataset(const std::string& name, const std::function<Dataset()>& make);

// The shared data (../shared/data): $MOCAPDB_DATA, else the build's MOCAPDB_SHARED_DATA.
std::filesystem::path SharedDataDir();

// The directory the benchmark databases go to: $MOCAPDB_BENCH_DIR, or a fresh
// directory under /var/tmp removed when the process exits.
const std::string& BenchDirectory();

// The store `store` holding every motion of `dataset` in `layout`, built (and
// checked: one get per motion compared with the source) on first use. Asking
// for another store closes and deletes the previous one, so one store's files
// exist at a time.
Result<MotionStore*> OpenStore(const Dataset& dataset, const std::string& store,
                               const Layout& layout);

// One get: which motion, which frames, which joints (empty = all).
struct Probe {
  uint32_t motion = 0;
  FrameRange frames;
  std::vector<uint32_t> joints;
};

struct GetWorkload {
  const Dataset* dataset = nullptr;
  EngineVariant engine;
  Layout layout;
  bool cold = false;  // reopen the store and drop its pages before each get
  bool root_positions = true;
  // Joint-major output only mocapdb supports (the baselines' fragments are
  // decoded frame-major, as the paper's poses are).
  PoseOrder order = PoseOrder::kFrameMajor;
  std::vector<Probe> probes;  // cycled through in order
};

// The timed loop: each iteration gets the next probe. Before timing, every
// probe is read once and compared with the source, so warm runs find the data
// in the engine's cache and the page cache. Cold iterations reopen the store
// and drop its files from the page cache with the timer paused.
// Skips with a reason if the store cannot be built, a cold run is impossible
// here, or a get returns wrong numbers.
void RunGets(benchmark::State& state, const GetWorkload& workload);

// The engine alone: each iteration copies the whole entry under the next key
// of `keys` (for FullAccess: header, bind pose and every pose) into a buffer,
// with no deserialization. Baselines only; skips for other stores.
void RunValueGets(benchmark::State& state, const Dataset& dataset, const std::string& store,
                  const Layout& layout, const std::vector<uint32_t>& motions);

// Bytes a probe returns: rotations of the requested joints and root positions.
uint64_t ProbeBytes(const Probe& probe, uint32_t joint_count, bool root_positions);

// Compares what a get returned (in `order`) with the source motion; empty if
// equal, else a description of the first difference.
std::string CompareWithSource(const Motion& motion, const Probe& probe, PoseOrder order,
                              const PoseBuffer& out);

// The common benchmark settings: real time (cold runs wait on I/O),
// microseconds; a cold benchmark runs `cold_iterations` gets; a warm one five
// repetitions, reported as aggregates with "min" among them (the report uses it).
benchmark::internal::Benchmark* Configure(benchmark::internal::Benchmark* benchmark, bool cold,
                                          int cold_iterations = 5);

// Registers the get benchmark `name`: RunGets over the probes `probes()` makes
// of the dataset `dataset()` stored by `engine` in `layout`, configured
// (Configure) for `cold`. Both are called when the benchmark runs, not here, so
// a benchmark that a filter leaves out generates no data.
void RegisterGetBenchmark(const std::string& name, const EngineVariant& engine,
                          const Layout& layout, bool cold, std::function<const Dataset&()> dataset,
                          std::function<std::vector<Probe>()> probes);

// The main() of a benchmark program: Google Benchmark's flags, then
// `register_benchmarks`, then the benchmarks the flags select. Returns 0.
int RunBenchmarkProgram(int argc, char** argv, void (*register_benchmarks)());

// "BM_<workload>/<engine>/<layout>/<shape>/<part>/<warm|cold>"; the layout
// of the memcpy floor is "floor" (it has none); "+zstd" follows a
// compressed layout.
std::string BenchmarkName(std::string_view workload, const EngineVariant& engine,
                          const Layout& layout, const std::string& shape, const std::string& part,
                          bool cold);
// The same without the cache state, for workloads that are not gets.
std::string BenchmarkName(std::string_view workload, const EngineVariant& engine,
                          const Layout& layout, const std::string& shape, const std::string& part);

// prefix followed by the decimal number ("m38-" 7 -> "m38-7"). (Spelled out
// because GCC 12 warns falsely on "literal" + std::to_string(n) under -O2.)
std::string Numbered(std::string_view prefix, uint64_t number);

// "4000x38".
std::string ShapeName(uint32_t frames, uint32_t joints);

// Deterministic random numbers for probe choice (SplitMix64).
class ProbeRandom {
 public:
  explicit ProbeRandom(uint64_t seed) : state_(seed) {}
  uint64_t Next();
  // Uniform in [0, bound). REQUIRES: bound > 0.
  uint32_t Below(uint32_t bound) { return uint32_t(Next() % bound); }

 private:
  uint64_t state_;
};

}  // namespace mocapdb::bench
