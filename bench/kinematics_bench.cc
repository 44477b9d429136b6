// Forward kinematics and Euler conversion on their own, one thread: the math
// that motion/kinematics.cc and motion/euler.cc do (with Eigen since the refold
// of issue 11), measured apart from parsing so a change in it shows.
//
// Workloads:
//   BM_GlobalPositions/cmu_hahne  GlobalPositions over every frame of the 5 classic
//                                 CMU conversions (31 joints), parsed before timing
//   BM_GlobalPositions/synthetic  the same over generated CMU-like motions
//   BM_EulerToQuat                EulerToQuat of 3-channel ZXY angles (the import path)
//   BM_QuatToEuler                QuatToEuler back to ZXY angles (the BVH export path)
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "bench/baselines/harness.h"
#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/bvh_reader.h"
#include "motion/euler.h"
#include "motion/kinematics.h"

namespace {

std::vector<mocapdb::Motion> LoadMotions(const std::string& name) {
  std::vector<mocapdb::Motion> motions;
  if (name == "synthetic") {
    for (uint64_t seed = 1; seed <= 4; ++seed) {
      motions.push_back(
          mocapdb::synth::GenerateMotion(mocapdb::synth::CmuLikeSkeleton(), 2000, seed));
    }
    return motions;
  }
  std::filesystem::path dir = mocapdb::bench::SharedDataDir() / "bvh" / name;
  std::error_code error;
  if (!std::filesystem::is_directory(dir, error)) return motions;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".bvh") continue;
    auto document = mocapdb::ReadBvhFile(entry.path().string());
    if (document.ok()) motions.push_back(std::move(document->motion));
  }
  return motions;
}

void BM_GlobalPositions(benchmark::State& state, const std::string& name) {
  const std::vector<mocapdb::Motion> motions = LoadMotions(name);
  if (motions.empty()) {
    state.SkipWithError(("no BVH files under ../shared/data/bvh/" + name).c_str());
    return;
  }
  int64_t joint_frames = 0;
  for (auto _ : state) {
    for (const mocapdb::Motion& motion : motions) {
      std::vector<mocapdb::Vec3> positions =
          mocapdb::GlobalPositions(motion, mocapdb::FrameRange{0, motion.frame_count});
      benchmark::DoNotOptimize(positions.data());
      joint_frames += static_cast<int64_t>(positions.size());
    }
  }
  state.counters["joint-frames/s"] =
      benchmark::Counter(static_cast<double>(joint_frames), benchmark::Counter::kIsRate);
}

// 4096 random ZXY angle triples in (-180, 180) degrees, the same every run.
std::vector<double> RandomAngles() {
  std::mt19937_64 random(42);
  std::uniform_real_distribution<double> angle(-180.0, 180.0);
  std::vector<double> degrees(3 * 4096);
  for (double& d : degrees) d = angle(random);
  return degrees;
}

const mocapdb::RotationOrder kZxy{{2, 0, 1}, 3};

void BM_EulerToQuat(benchmark::State& state) {
  const std::vector<double> degrees = RandomAngles();
  for (auto _ : state) {
    for (size_t i = 0; i < degrees.size(); i += 3) {
      benchmark::DoNotOptimize(mocapdb::EulerToQuat(kZxy, &degrees[i]));
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(degrees.size() / 3));
}

void BM_QuatToEuler(benchmark::State& state) {
  const std::vector<double> degrees = RandomAngles();
  std::vector<mocapdb::Quat> quats;
  for (size_t i = 0; i < degrees.size(); i += 3) {
    quats.push_back(mocapdb::EulerToQuat(kZxy, &degrees[i]));
  }
  double out[3];
  for (auto _ : state) {
    for (const mocapdb::Quat& q : quats) {
      mocapdb::QuatToEuler(q, kZxy, out);
      benchmark::DoNotOptimize(out);
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(quats.size()));
}

BENCHMARK_CAPTURE(BM_GlobalPositions, cmu_hahne, std::string("cmu-hahne"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GlobalPositions, synthetic, std::string("synthetic"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EulerToQuat)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QuatToEuler)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
