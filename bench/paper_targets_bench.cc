// Issue 7's targets on motions of the paper's size (4,000 frames of 38
// joints, 2.5 MB) in every access mode: whole-motion gets, one joint, a frame
// range, warm and cold, for mocapdb, every baseline and the memcpy floor of
// the same bytes; and each baseline engine's bare copy of a whole FullAccess
// value (no deserialization), the floor of any design that stores the motion
// as one value in that engine.
//
//   BM_Get/<engine>/<layout>/4000x38/all/<warm|cold>         whole motion, root positions
//   BM_Get/<engine>/<layout>/4000x38/joint/<warm|cold>       one random joint, every frame
//   BM_Get/<engine>/<layout>/4000x38/frames:400/<warm|cold>  400 random consecutive frames
//   BM_GetValue/<engine>/FullAccess/4000x38/all/warm         the engine's copy of the value
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "bench/baselines/harness.h"
#include "tools/synth/synthetic_corpus.h"

namespace mocapdb::bench {
namespace {

constexpr uint32_t kFrames = 4000;
constexpr uint32_t kJoints = 38;
constexpr uint32_t kMotions = 8;
constexpr uint32_t kRangeFrames = 400;
constexpr uint32_t kProbes = 64;
constexpr uint32_t kBlock = 200;

Dataset MakeMotions() {
  Dataset dataset;
  auto skeleton = synth::SkeletonWithJoints(kJoints);
  for (uint32_t i = 0; i < kMotions; ++i) {
    dataset.motions.push_back({Numbered("m38-", i),
                               synth::GenerateMotion(skeleton, kFrames, 7000 + i)});
  }
  return dataset;
}

const Dataset& Motions() { return GetDataset("targets", MakeMotions); }

struct Part {
  std::string name;
  bool root_positions;
  std::vector<Probe> (*probes)();
};

std::vector<Probe> WholeProbes() {
  ProbeRandom random(1);
  std::vector<Probe> probes;
  for (uint32_t i = 0; i < kProbes; ++i) probes.push_back({random.Below(kMotions), {0, kFrames}, {}});
  return probes;
}

std::vector<Probe> JointProbes() {
  ProbeRandom random(2);
  std::vector<Probe> probes;
  for (uint32_t i = 0; i < kProbes; ++i) {
    probes.push_back({random.Below(kMotions), {0, kFrames}, {1 + random.Below(kJoints - 1)}});
  }
  return probes;
}

std::vector<Probe> RangeProbes() {
  ProbeRandom random(3);
  std::vector<Probe> probes;
  for (uint32_t i = 0; i < kProbes; ++i) {
    uint32_t begin = random.Below(kFrames - kRangeFrames + 1);
    probes.push_back({random.Below(kMotions), {begin, begin + kRangeFrames}, {}});
  }
  return probes;
}

std::vector<Layout> Layouts() {
  std::vector<Layout> layouts;
  for (const char* mode : {"full", "frame:200", "joint", "joint-frame:200"}) {
    layouts.push_back(*ParseAccessMode(mode));
  }
  return layouts;
}

void RegisterGets() {
  const std::vector<Part> parts = {{"all", true, WholeProbes},
                                   {"joint", false, JointProbes},
                                   {Numbered("frames:", kRangeFrames), true, RangeProbes}};
  std::string shape = ShapeName(kFrames, kJoints);
  for (const EngineVariant& engine : GetEngines()) {
    bool floor = engine.store == "memcpy";
    for (const Layout& layout : Layouts()) {
      if (floor && layout.mode != AccessMode::kFullAccess) continue;
      for (bool cold : {false, true}) {
        if (cold && floor) continue;
        for (const Part& part : parts) {
          std::string name = BenchmarkName("Get", engine, layout, shape, part.name, cold);
          auto* benchmark = benchmark::RegisterBenchmark(
              name.c_str(), [=](benchmark::State& state) {
                GetWorkload workload;
                workload.dataset = &Motions();
                workload.engine = engine;
                workload.layout = layout;
                workload.cold = cold;
                workload.root_positions = part.root_positions;
                workload.probes = part.probes();
                RunGets(state, workload);
              });
          Configure(benchmark, cold);
        }
      }
    }
  }
}

void RegisterValueGets() {
  Layout full;
  std::vector<uint32_t> motions;
  for (const Probe& probe : WholeProbes()) motions.push_back(probe.motion);
  for (const EngineVariant& engine : GetEngines()) {
    if (engine.store == "memcpy" || engine.store == "mocapdb") continue;
    std::string name =
        BenchmarkName("GetValue", engine, full, ShapeName(kFrames, kJoints), "all", false);
    auto* benchmark = benchmark::RegisterBenchmark(
        name.c_str(), [=](benchmark::State& state) {
          RunValueGets(state, Motions(), engine.store, full, motions);
        });
    Configure(benchmark, false);
  }
}

}  // namespace
}  // namespace mocapdb::bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  mocapdb::bench::RegisterGets();
  mocapdb::bench::RegisterValueGets();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
