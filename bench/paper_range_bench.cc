// Section 4.1.2 of the paper: random frame ranges of one long motion (the
// paper used CMU 12_04, tai chi, 18,000+ frames; a generated motion of 18,000
// frames on the CMU skeleton stands in), in FullAccess, ByFrame:10,
// ByFrame:200, ByJoint and ByJointAndFrame:200. First loads (store reopened,
// its pages dropped from the page cache) against later loads (warm).
//
//   BM_Range/<engine>/<layout>/18000x31/frames:<n>/cold   first loads
//   BM_Range/<engine>/<layout>/18000x31/frames:<n>/warm   later loads
// Every range asks for all joints and the root positions.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "bench/baselines/harness.h"
#include "generated_corpus/synthetic_corpus.h"

namespace mocapdb::bench {
namespace {

constexpr uint32_t kFrames = 18000;
constexpr uint32_t kRangeLengths[] = {10, 100, 1000, 5000, 18000};
constexpr uint32_t kProbes = 32;

Dataset MakeLongMotion() {
  Dataset dataset;
  dataset.motions.push_back(
      {"12_04-generated", synth::GenerateMotion(synth::CmuLikeSkeleton(), kFrames, 1204)});
  return dataset;
}

const Dataset& LongMotion() { return GetDataset("long", MakeLongMotion); }

std::vector<Probe> RangeProbes(uint32_t length) {
  ProbeRandom random(length);
  std::vector<Probe> probes;
  for (uint32_t i = 0; i < kProbes; ++i) {
    uint32_t begin = random.Below(kFrames - length + 1);
    probes.push_back({0, {begin, begin + length}, {}});
  }
  return probes;
}

void Register() {
  std::vector<Layout> layouts;
  for (const char* mode : {"full", "frame:10", "frame:200", "joint", "joint-frame:200"}) {
    layouts.push_back(*ParseAccessMode(mode));
  }
  uint32_t joints = uint32_t(synth::CmuLikeSkeleton()->joint_count());
  std::string shape = ShapeName(kFrames, joints);
  for (const EngineVariant& engine : GetEngines()) {
    bool floor = engine.store == "memcpy";
    for (const Layout& layout : layouts) {
      if (floor && layout.mode != AccessMode::kFullAccess) continue;
      for (bool cold : {true, false}) {
        if (cold && floor) continue;
        for (uint32_t length : kRangeLengths) {
          std::string part = Numbered("frames:", length);
          RegisterGetBenchmark(BenchmarkName("Range", engine, layout, shape, part, cold), engine,
                               layout, cold, LongMotion, [length] { return RangeProbes(length); });
        }
      }
    }
  }
}

}  // namespace
}  // namespace mocapdb::bench

int main(int argc, char** argv) {
  return mocapdb::bench::RunBenchmarkProgram(argc, argv, mocapdb::bench::Register);
}
