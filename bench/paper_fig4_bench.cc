// Figure 4 of the paper: FullAccess get time for random keys over a grid of
// joint count by frame count (20 motions per cell, up to the paper's 38 joints
// and 4,000 frames), for mocapdb, every baseline and the memcpy floor.
//
//   BM_Get/<engine>/FullAccess/<frames>x<joints>/all/warm   every cell
//   BM_Get/<engine>/FullAccess/4000x<joints>/all/cold       the 4,000-frame row
//   BM_Get/memcpy/floor/<frames>x<joints>/all/warm          the floor
// Paper (2008 laptop, BDB/TC): 4,000 frames of 1 joint ~20 ms, of 38 joints ~140 ms.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "bench/baselines/harness.h"
#include "generated_corpus/synthetic_corpus.h"

namespace mocapdb::bench {
namespace {

constexpr uint32_t kFrameCounts[] = {250, 500, 1000, 2000, 4000};
constexpr uint32_t kJointCounts[] = {1, 5, 10, 20, 38};
constexpr uint32_t kKeysPerCell = 20;
constexpr uint32_t kProbesPerCell = 60;

std::string CellKey(uint32_t frames, uint32_t joints, uint32_t index) {
  return Numbered(Numbered(Numbered("f", frames) + "j", joints) + "-", index);
}

Dataset MakeGrid() {
  Dataset dataset;
  for (uint32_t joints : kJointCounts) {
    auto skeleton = synth::SkeletonWithJoints(joints);
    for (uint32_t frames : kFrameCounts) {
      for (uint32_t i = 0; i < kKeysPerCell; ++i) {
        uint64_t seed = uint64_t{frames} * 1000003 + joints * 101 + i;
        dataset.motions.push_back(
            {CellKey(frames, joints, i), synth::GenerateMotion(skeleton, frames, seed)});
      }
    }
  }
  return dataset;
}

const Dataset& Grid() { return GetDataset("fig4", MakeGrid); }

// Random keys of one cell, whole motions.
std::vector<Probe> CellProbes(uint32_t frames, uint32_t joints) {
  const Dataset& grid = Grid();
  std::vector<uint32_t> cell;
  for (uint32_t m = 0; m < grid.motions.size(); ++m) {
    const Motion& motion = grid.motions[m].motion;
    if (motion.frame_count == frames && motion.joint_count() == joints) cell.push_back(m);
  }
  ProbeRandom random(frames * 31 + joints);
  std::vector<Probe> probes;
  for (uint32_t i = 0; i < kProbesPerCell; ++i) {
    probes.push_back({cell[random.Below(uint32_t(cell.size()))], {0, frames}, {}});
  }
  return probes;
}

void Register() {
  Layout full;
  for (const EngineVariant& engine : GetEngines()) {
    for (bool cold : {false, true}) {
      if (cold && engine.store == "memcpy") continue;
      for (uint32_t frames : kFrameCounts) {
        if (cold && frames != 4000) continue;
        for (uint32_t joints : kJointCounts) {
          std::string name =
              BenchmarkName("Get", engine, full, ShapeName(frames, joints), "all", cold);
          RegisterGetBenchmark(name, engine, full, cold, Grid,
                               [frames, joints] { return CellProbes(frames, joints); });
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
