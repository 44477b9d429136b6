// Sampling a pose at a time (engine/sample.h, spec/sampling.md), warm cache,
// one thread, the floor in the same run:
//   BM_Sample/<skeleton>/<layout>/<order>       Sampler::Sample, interpolated
//   BM_DatabaseSample/<skeleton>/<layout>/<order>  Database::Sample (no Sampler)
//   BM_MemcpyTwoFrames/<skeleton>/<order>       memcpy of the two frames a sample
//                                               reads, from a frame-major array
// Skeletons: cmu31 (the CMU conversion's 31 joints), nodes38 (38 joints, the
// paper's count), joints99 (the iClone CMU files' 99). 4,000 frames at 120 fps
// (generated_corpus/), sampled at 60 fps times that fall between frames:
// forward (t += 1/60 s, wrapping), backward, random (a fixed random sequence).
// Every layout is the same arithmetic uncompressed; zstd layouts show a seek's
// cost: ByFrame:10 decodes a 10-frame block per block change, FullAccess
// decodes the whole motion once into the Sampler.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench/baselines/scratch_database.h"
#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/database.h"
#include "mocapdb/sample.h"

namespace mocapdb {
namespace {

constexpr uint32_t kFrames = 4000;
constexpr double kFrameTime = 1.0 / 120;
constexpr size_t kTimes = 4096;

const char* const kSkeletons[] = {"cmu31", "nodes38", "joints99"};
const char* const kLayouts[] = {"full",
                                "frame:10",
                                "joint",
                                "joint-frame:10",
                                "full+zstd",
                                "frame:10+zstd",
                                "joint-frame:100+zstd"};
const char* const kOrders[] = {"forward", "backward", "random"};

std::shared_ptr<const Skeleton> SkeletonFor(const std::string& name) {
  if (name == "cmu31") return synth::CmuLikeSkeleton();
  return synth::SkeletonWithJoints(name == "nodes38" ? 38 : 99);
}

std::string Key(const std::string& skeleton, const std::string& layout) {
  return skeleton + "/" + layout;
}

class Fixture {
 public:
  static Fixture& Get() {
    static Fixture fixture;
    return fixture;
  }
  const Database& db() const { return scratch_.db(); }
  const Motion& motion(const std::string& skeleton) const { return motions_.at(skeleton); }

 private:
  Fixture() : scratch_("sample-bench", [this](Database& writer) { return Fill(writer); }) {}

  Status Fill(Database& writer) {
    for (const char* skeleton : kSkeletons) {
      Motion motion = synth::GenerateMotion(SkeletonFor(skeleton), kFrames, 7, kFrameTime);
      for (const char* layout : kLayouts) {
        MOCAPDB_RETURN_IF_ERROR(
            writer.Put(Key(skeleton, layout), motion, bench::BenchLayout(layout)));
      }
      motions_.emplace(skeleton, std::move(motion));
    }
    return Status::Ok();
  }

  std::map<std::string, Motion> motions_;
  bench::ScratchDatabase scratch_;  // last: built from the members above
};

// Sample times at 60 fps (between the 120 fps frames, alpha 0.25 or so) in
// the order named.
std::vector<double> TimesFor(const std::string& order) {
  std::vector<double> times(kTimes);
  const double step = 1.0 / 60 + 0.25 * kFrameTime;
  const double length = kFrames * kFrameTime;
  for (size_t i = 0; i < kTimes; ++i) times[i] = std::fmod(i * step, length - kFrameTime);
  if (order == "backward") std::reverse(times.begin(), times.end());
  if (order == "random") {
    std::mt19937_64 random(3);
    std::uniform_real_distribution<double> any(0.0, length - kFrameTime);
    for (double& t : times) t = any(random);
  }
  return times;
}

void BM_Sample(benchmark::State& state, const std::string& skeleton, const std::string& layout,
               const std::string& order) {
  const Database& db = Fixture::Get().db();
  MotionRef ref = *db.Find(Key(skeleton, layout));
  auto sampler = Sampler::Create(db, ref);
  if (!sampler.ok()) return state.SkipWithError(sampler.status().ToString().c_str());
  std::vector<Quat> rotations(ref.joint_count());
  Vec3 root;
  PoseBuffer out{rotations, {&root, 1}, {}};
  const std::vector<double> times = TimesFor(order);
  SampleOptions options;
  // Warm: a compressed Sampler decodes its first block here, not in the loop.
  (void)sampler->Sample(times[0], options, out);
  size_t i = 0;
  for (auto _ : state) {
    Status status = sampler->Sample(times[i++ % kTimes], options, out);
    if (!status.ok()) state.SkipWithError(status.ToString().c_str());
    benchmark::DoNotOptimize(rotations.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(state.iterations() * 2 * int64_t{ref.joint_count()} * sizeof(Quat));
}

void BM_DatabaseSample(benchmark::State& state, const std::string& skeleton,
                       const std::string& layout, const std::string& order) {
  const Database& db = Fixture::Get().db();
  MotionRef ref = *db.Find(Key(skeleton, layout));
  std::vector<Quat> rotations(ref.joint_count());
  Vec3 root;
  PoseBuffer out{rotations, {&root, 1}, {}};
  const std::vector<double> times = TimesFor(order);
  SampleOptions options;
  size_t i = 0;
  for (auto _ : state) {
    Status status = db.Sample(ref, times[i++ % kTimes], options, out);
    if (!status.ok()) state.SkipWithError(status.ToString().c_str());
    benchmark::DoNotOptimize(rotations.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(state.iterations() * 2 * int64_t{ref.joint_count()} * sizeof(Quat));
}

// The floor: the bytes a sample reads (two frames of every joint) copied from
// a frame-major array, at the same frames in the same order.
void BM_MemcpyTwoFrames(benchmark::State& state, const std::string& skeleton,
                        const std::string& order) {
  const Motion& motion = Fixture::Get().motion(skeleton);
  const size_t joints = motion.joint_count();
  std::vector<Quat> out(2 * joints);
  const std::vector<double> times = TimesFor(order);
  size_t i = 0;
  for (auto _ : state) {
    const uint32_t frame = static_cast<uint32_t>(times[i++ % kTimes] / kFrameTime);
    std::memcpy(out.data(), &motion.rotations[frame * joints], 2 * joints * sizeof(Quat));
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(state.iterations() * 2 * int64_t(joints) * sizeof(Quat));
}

// Warm benchmarks on shared cores: five repetitions, the least is reported
// (as bench/baselines/harness.cc does for the paper programs).
void Repeat(benchmark::internal::Benchmark* benchmark) {
  benchmark->Repetitions(5)->ReportAggregatesOnly(true)->ComputeStatistics(
      "min", [](const std::vector<double>& values) {
        return *std::min_element(values.begin(), values.end());
      });
}

int Register() {
  for (const char* skeleton : kSkeletons) {
    for (const char* order : kOrders) {
      benchmark::RegisterBenchmark(
          ("BM_MemcpyTwoFrames/" + std::string(skeleton) + "/" + order).c_str(), BM_MemcpyTwoFrames,
          std::string(skeleton), std::string(order));
      for (const char* layout : kLayouts) {
        std::string name = std::string(skeleton) + "/" + layout + "/" + order;
        benchmark::RegisterBenchmark(("BM_Sample/" + name).c_str(), BM_Sample,
                                     std::string(skeleton), std::string(layout), std::string(order))
            ->Apply(Repeat);
      }
      for (const char* layout : {"full", "frame:10+zstd"}) {
        std::string name = std::string(skeleton) + "/" + layout + "/" + order;
        benchmark::RegisterBenchmark(("BM_DatabaseSample/" + name).c_str(), BM_DatabaseSample,
                                     std::string(skeleton), std::string(layout), std::string(order))
            ->Apply(Repeat);
      }
    }
  }
  return 0;
}
const int registered = Register();

}  // namespace
}  // namespace mocapdb

BENCHMARK_MAIN();
