// The raw motion database's own targets (issue 3), warm cache, one thread:
//   BM_Find                    key lookup in a directory of 2,000 motions (< 200 ns)
//   BM_FindGetSmall            a runtime's small read: Find a random key, then Get all of
//                              its 8 frames x 31 joints, verified (1 and 2 threads: the
//                              MotionRef pins its snapshot, one shared atomic count)
//   BM_CopyMotionRef           copying a MotionRef and dropping the copy
//   BM_View/<mode>             a zero-copy view of one joint over 4,000 frames (< 200 ns)
//   BM_ViewSum/<mode>          the same view with every element read (data touched)
//   BM_Get/<mode>/<order>/<v>  all 4,000 frames x 38 joints into a caller buffer,
//                              checksums verified (v=1) or not (v=0)
//   BM_Memcpy                  memcpy of the same 2.43 MB from the heap
//   BM_MemcpyFromMap           memcpy of the 2.43 MB from the map: the floor (Get within 1.5x)
//   BM_GetOneJoint/<mode>      one joint over 4,000 frames, verified (ByJoint vs
//                              FullAccess, uncompressed and zstd)
// The motion is generated (generated_corpus/): a 38-joint skeleton, 4,000 frames at
// 120 fps, every joint moving (no constant columns), so Get copies all 2.43 MB.
#include <benchmark/benchmark.h>

#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench/baselines/scratch_database.h"
#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/database.h"

namespace mocapdb {
namespace {

constexpr uint32_t kFrames = 4000;
constexpr uint32_t kJoints = 38;

const char* const kModes[] = {"full",           "frame:10",        "frame:100", "joint",
                              "joint-frame:10", "joint-frame:100", "full+zstd", "joint+zstd"};

// One database, built once per run in a temporary directory.
class Fixture {
 public:
  static Fixture& Get() {
    static Fixture fixture;
    return fixture;
  }
  const Database& db() const { return scratch_.db(); }
  const Motion& motion() const { return motion_; }
  const std::vector<std::string>& keys() const { return keys_; }

 private:
  Fixture()
      : motion_(synth::GenerateMotion(synth::SkeletonWithJoints(kJoints), kFrames, 42)),
        scratch_("engine-bench", [this](Database& writer) { return Fill(writer); }) {}

  Status Fill(Database& writer) {
    for (const char* mode : kModes) {
      MOCAPDB_RETURN_IF_ERROR(writer.Put(mode, motion_, bench::BenchLayout(mode)));
    }
    Motion small = synth::GenerateMotion(synth::CmuLikeSkeleton(), 8, 1);
    for (int i = 0; i < 2000; ++i) {
      keys_.push_back("subject_" + std::to_string(i / 20) + "/trial_" + std::to_string(i % 20));
      MOCAPDB_RETURN_IF_ERROR(writer.Put(keys_.back(), small, bench::BenchLayout("full")));
    }
    return Status::Ok();
  }

  Motion motion_;
  std::vector<std::string> keys_;
  bench::ScratchDatabase scratch_;  // last: built from the members above
};

MotionRef Ref(const std::string& key) { return *Fixture::Get().db().Find(key); }

void BM_Find(benchmark::State& state) {
  const Database& db = Fixture::Get().db();
  const std::vector<std::string>& keys = Fixture::Get().keys();
  std::vector<size_t> order(4096);
  std::mt19937 rng(1);
  for (size_t& i : order) i = rng() % keys.size();
  size_t n = 0;
  for (auto _ : state) {
    auto ref = db.Find(keys[order[n++ & 4095]]);
    benchmark::DoNotOptimize(ref);
  }
}
BENCHMARK(BM_Find);

void BM_FindGetSmall(benchmark::State& state) {
  const Database& db = Fixture::Get().db();
  const std::vector<std::string>& keys = Fixture::Get().keys();
  std::vector<size_t> order(4096);
  std::mt19937 rng(1 + state.thread_index());
  for (size_t& i : order) i = rng() % keys.size();
  const MotionRef first = Ref(keys[0]);
  std::vector<Quat> rotations(size_t{first.frame_count()} * first.joint_count());
  std::vector<Vec3> root(first.frame_count());
  GetRequest request;
  request.frames = FrameRange{0, first.frame_count()};
  size_t n = 0;
  for (auto _ : state) {
    Result<MotionRef> ref = db.Find(keys[order[n++ & 4095]]);
    Status status =
        ref.ok() ? db.Get(*ref, request, PoseBuffer{rotations, root, {}}) : ref.status();
    if (!status.ok()) state.SkipWithError(status.ToString().c_str());
    benchmark::DoNotOptimize(rotations.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_FindGetSmall)->Threads(1)->Threads(2)->UseRealTime();

void BM_CopyMotionRef(benchmark::State& state) {
  const MotionRef ref = Ref("full");
  for (auto _ : state) {
    MotionRef copy = ref;
    benchmark::DoNotOptimize(copy);
  }
}
BENCHMARK(BM_CopyMotionRef);

void BM_View(benchmark::State& state, const std::string& mode) {
  const Database& db = Fixture::Get().db();
  MotionRef ref = Ref(mode);
  uint32_t joint = 0;
  for (auto _ : state) {
    auto view = db.Rotations(ref, joint, FrameRange{0, kFrames});
    benchmark::DoNotOptimize(view);
    joint = (joint + 7) % kJoints;
  }
}

void BM_ViewSum(benchmark::State& state, const std::string& mode) {
  const Database& db = Fixture::Get().db();
  MotionRef ref = Ref(mode);
  uint32_t joint = 0;
  for (auto _ : state) {
    auto view = db.Rotations(ref, joint, FrameRange{0, kFrames});
    float sum = 0;
    for (uint32_t i = 0; i < view->size(); ++i) sum += (*view)[i].x;
    benchmark::DoNotOptimize(sum);
    joint = (joint + 7) % kJoints;
  }
  state.SetBytesProcessed(state.iterations() * int64_t{kFrames} * sizeof(Quat));
}

void BM_Get(benchmark::State& state, const std::string& mode, PoseOrder order, bool verify) {
  const Database& db = Fixture::Get().db();
  MotionRef ref = Ref(mode);
  std::vector<Quat> rotations(size_t{kFrames} * kJoints);
  GetRequest request;
  request.frames = FrameRange{0, kFrames};
  request.order = order;
  request.verify_checksums = verify;
  for (auto _ : state) {
    Status status = db.Get(ref, request, PoseBuffer{rotations, {}, {}});
    if (!status.ok()) state.SkipWithError(status.ToString().c_str());
    benchmark::DoNotOptimize(rotations.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(state.iterations() * int64_t{kFrames} * kJoints * sizeof(Quat));
}

void BM_Memcpy(benchmark::State& state) {
  const Motion& motion = Fixture::Get().motion();
  std::vector<Quat> out(motion.rotations.size());
  for (auto _ : state) {
    std::memcpy(out.data(), motion.rotations.data(), out.size() * sizeof(Quat));
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(state.iterations() * int64_t(out.size() * sizeof(Quat)));
}
BENCHMARK(BM_Memcpy);

// The same floor from the map itself: the FullAccess motion's 38 column chunks
// lie back to back in its data region, so this copies exactly the bytes a Get
// of it reads, from the same pages.
void BM_MemcpyFromMap(benchmark::State& state) {
  const Database& db = Fixture::Get().db();
  auto view = db.Rotations(Ref("full"), 0, FrameRange{0, kFrames});
  const auto* source = reinterpret_cast<const std::byte*>(view->Pointer(0));
  size_t bytes = size_t{kFrames} * kJoints * sizeof(Quat);
  std::vector<std::byte> out(bytes);
  for (auto _ : state) {
    std::memcpy(out.data(), source, bytes);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(state.iterations() * int64_t(bytes));
}
BENCHMARK(BM_MemcpyFromMap);

void BM_GetOneJoint(benchmark::State& state, const std::string& mode) {
  const Database& db = Fixture::Get().db();
  MotionRef ref = Ref(mode);
  std::vector<Quat> rotations(kFrames);
  uint32_t joint = 0;
  GetRequest request;
  request.frames = FrameRange{0, kFrames};
  for (auto _ : state) {
    request.joints = std::span<const uint32_t>(&joint, 1);
    Status status = db.Get(ref, request, PoseBuffer{rotations, {}, {}});
    if (!status.ok()) state.SkipWithError(status.ToString().c_str());
    benchmark::DoNotOptimize(rotations.data());
    joint = (joint + 7) % kJoints;
  }
  state.SetBytesProcessed(state.iterations() * int64_t{kFrames} * sizeof(Quat));
}

int Register() {
  for (const char* mode : kModes) {
    std::string name = mode;
    bool compressed = name.find("zstd") != std::string::npos;
    if (!compressed) {
      benchmark::RegisterBenchmark(("BM_View/" + name).c_str(), BM_View, name);
      benchmark::RegisterBenchmark(("BM_ViewSum/" + name).c_str(), BM_ViewSum, name);
    }
    for (bool verify : {true, false}) {
      benchmark::RegisterBenchmark(
          ("BM_Get/" + name + "/frame_major/" + (verify ? "1" : "0")).c_str(), BM_Get, name,
          PoseOrder::kFrameMajor, verify);
      if (name == "full" || name == "joint") {
        benchmark::RegisterBenchmark(
            ("BM_Get/" + name + "/joint_major/" + (verify ? "1" : "0")).c_str(), BM_Get, name,
            PoseOrder::kJointMajor, verify);
      }
    }
    if (name == "full" || name == "joint" || compressed) {
      benchmark::RegisterBenchmark(("BM_GetOneJoint/" + name).c_str(), BM_GetOneJoint, name);
    }
  }
  return 0;
}
const int kRegistered = Register();

}  // namespace
}  // namespace mocapdb

BENCHMARK_MAIN();
