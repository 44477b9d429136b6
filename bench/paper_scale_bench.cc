// Scale: how a random whole-motion get grows with the number of motions stored,
// from 100 to 100,000 (generated). The motions are small (8 frames of an
// 8-joint skeleton, 1,120 bytes of poses) so that 100,000 of them fit in the
// run's time budget: the experiment is about the index and the cache, not
// about bandwidth (Figure 4 and the targets cover that).
//
//   BM_Scale/<engine>/FullAccess/motions:<n>/8x8/<warm|cold>
// bdb-hash-4k@16MiB is Berkeley DB with a 16 MiB cache, smaller than the
// largest databases and than the data the probes touch (up to 16,384 random
// motions): the case of a database larger than the engine's cache.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <vector>

#include "bench/baselines/harness.h"
#include "generated_corpus/synthetic_corpus.h"

namespace mocapdb::bench {
namespace {

constexpr uint32_t kMotionCounts[] = {100, 1000, 10000, 100000};
constexpr uint32_t kFrames = 8;
constexpr uint32_t kJoints = 8;
constexpr uint32_t kMaxProbes = 16384;

const Dataset& Corpus(uint32_t motions) {
  return GetDataset(Numbered("scale-", motions), [motions] {
    Dataset dataset;
    auto skeleton = synth::SkeletonWithJoints(kJoints);
    dataset.motions.reserve(motions);
    for (uint32_t i = 0; i < motions; ++i) {
      dataset.motions.push_back(
          {Numbered("s", i), synth::GenerateMotion(skeleton, kFrames, 500000 + i)});
    }
    return dataset;
  });
}

std::vector<Probe> RandomKeys(uint32_t motions) {
  ProbeRandom random(motions);
  std::vector<Probe> probes(std::min(motions, kMaxProbes));
  for (Probe& probe : probes) probe = {random.Below(motions), {0, kFrames}, {}};
  return probes;
}

std::vector<EngineVariant> ScaleEngines() {
  std::vector<EngineVariant> engines;
  for (const EngineVariant& engine : GetEngines()) {
    if (engine.store.ends_with("-64k")) continue;
    engines.push_back(engine);
    if (engine.store == "bdb-hash-4k")
      engines.push_back({"bdb-hash-4k@16MiB", "bdb-hash-4k@16MiB"});
  }
  return engines;
}

void Register() {
  Layout full;
  for (uint32_t motions : kMotionCounts) {
    for (const EngineVariant& engine : ScaleEngines()) {
      for (bool cold : {false, true}) {
        if (cold && engine.store == "memcpy") continue;
        std::string name = BenchmarkName("Scale", engine, full, Numbered("motions:", motions),
                                         ShapeName(kFrames, kJoints), cold);
        RegisterGetBenchmark(
            name, engine, full, cold, [motions]() -> const Dataset& { return Corpus(motions); },
            [motions] { return RandomKeys(motions); });
      }
    }
  }
}

}  // namespace
}  // namespace mocapdb::bench

int main(int argc, char** argv) {
  return mocapdb::bench::RunBenchmarkProgram(argc, argv, mocapdb::bench::Register);
}
