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
//   BM_Get/mocapdb/<layout>/4000x38/all:joint-major/warm    whole motion, joint-major output
//   BM_GetValue/<engine>/FullAccess/4000x38/all/warm         the engine's copy of the value
//   BM_View/mocapdb/<layout>/4000x38/joint/warm              a zero-copy view of one joint
//   BM_FindView/mocapdb/<layout>/4000x38/joint/warm          key lookup, then the view
//   BM_ViewTouch/mocapdb/<layout>/4000x38/joint/warm         lookup, view, every quaternion read
//   BM_ColdRead/disk-pread/floor/4000x38/<part>/cold         the disk's own speed for those bytes
//   BM_ColdRead/disk-pread-64k/floor/4000x38/<part>/cold     the same bytes in 64 KiB preads
//   BM_ColdRead/disk-map/floor/4000x38/<part>/cold           the same bytes copied out of a
//                                                            fresh mapping, advised
//   BM_Transpose/floor/4000x38/all/warm                       joint-major image -> frame-major
//                                                            rows and root positions: the floor
//                                                            of a frame-major get of a columnar
//                                                            file
//
// Cold cases run kColdRepetitions repetitions of 5 gets each and report the
// median repetition: other engineers' builds share the disk and the cores.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include "bench/baselines/harness.h"
#include "bench/baselines/mocapdb_store.h"
#include "bench/baselines/page_cache.h"
#include "generated_corpus/synthetic_corpus.h"

namespace mocapdb::bench {
namespace {

constexpr uint32_t kFrames = 4000;
constexpr uint32_t kJoints = 38;
constexpr uint32_t kMotions = 8;
constexpr uint32_t kRangeFrames = 400;
constexpr uint32_t kProbes = 64;
constexpr uint32_t kBlock = 200;
constexpr int kColdRepetitions = 5;

// Cold gets: several repetitions, the median reported (the warm ones keep the
// harness's least of five).
void ConfigureCold(benchmark::internal::Benchmark* benchmark) {
  benchmark->Repetitions(kColdRepetitions)->ReportAggregatesOnly(true);
}

Dataset MakeMotions() {
  Dataset dataset;
  auto skeleton = synth::SkeletonWithJoints(kJoints);
  for (uint32_t i = 0; i < kMotions; ++i) {
    dataset.motions.push_back(
        {Numbered("m38-", i), synth::GenerateMotion(skeleton, kFrames, 7000 + i)});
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
  for (uint32_t i = 0; i < kProbes; ++i)
    probes.push_back({random.Below(kMotions), {0, kFrames}, {}});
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

enum class ViewWork { kView, kFindView, kViewTouch };

// A zero-copy view of one joint over every frame: kView builds the view from a
// MotionRef found before timing; kFindView looks the key up first; kViewTouch
// does both and then reads (sums) every quaternion, block by contiguous block.
void RunViews(benchmark::State& state, const Layout& layout, ViewWork work) {
  Result<MotionStore*> opened = OpenStore(Motions(), "mocapdb", layout);
  if (!opened.ok()) {
    state.SkipWithError(opened.status().ToString().c_str());
    return;
  }
  const Database& database = dynamic_cast<MocapdbStore&>(**opened).database();
  std::vector<Probe> probes = JointProbes();
  std::vector<MotionRef> found;
  for (const StoredMotion& stored : Motions().motions) {
    Result<MotionRef> motion = database.Find(stored.key);
    if (!motion.ok()) {
      state.SkipWithError(motion.status().ToString().c_str());
      return;
    }
    found.push_back(*motion);
  }
  const std::vector<StoredMotion>& stored = Motions().motions;
  auto take_view = [&](const Probe& probe) -> Result<RotationView> {
    if (work == ViewWork::kView) {
      return database.Rotations(found[probe.motion], probe.joints[0], probe.frames);
    }
    MOCAPDB_ASSIGN_OR_RETURN(MotionRef motion, database.Find(stored[probe.motion].key));
    return database.Rotations(motion, probe.joints[0], probe.frames);
  };
  size_t next = 0;
  uint64_t bytes = 0;
  for (auto _ : state) {
    const Probe& probe = probes[next];
    next = next + 1 == probes.size() ? 0 : next + 1;
    Result<RotationView> view = take_view(probe);
    if (!view.ok()) {
      state.SkipWithError(view.status().ToString().c_str());
      break;
    }
    benchmark::DoNotOptimize(*view);
    if (work == ViewWork::kViewTouch) {
      float sum = 0.0f;
      uint32_t step = view->element_stride() / sizeof(Quat);
      for (uint32_t i = 0; i < view->size();) {
        uint32_t run = view->ContiguousFrom(i);
        const Quat* quat = view->Pointer(i);
        for (uint32_t k = 0; k < run; ++k, quat += step)
          sum += quat->w + quat->x + quat->y + quat->z;
        i += run;
      }
      benchmark::DoNotOptimize(sum);
      bytes += uint64_t{view->size()} * sizeof(Quat);
    }
  }
  if (work == ViewWork::kViewTouch) state.SetBytesProcessed(int64_t(bytes));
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
          auto* benchmark =
              benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& state) {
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
          if (cold) ConfigureCold(benchmark);
        }
      }
      if (engine.name != "mocapdb") continue;
      std::string joint_major =
          BenchmarkName("Get", engine, layout, shape, "all:joint-major", false);
      auto* benchmark =
          benchmark::RegisterBenchmark(joint_major.c_str(), [=](benchmark::State& state) {
            GetWorkload workload;
            workload.dataset = &Motions();
            workload.engine = engine;
            workload.layout = layout;
            workload.root_positions = true;
            workload.order = PoseOrder::kJointMajor;
            workload.probes = WholeProbes();
            RunGets(state, workload);
          });
      Configure(benchmark, false);
      const std::pair<ViewWork, const char*> views[] = {{ViewWork::kView, "View"},
                                                        {ViewWork::kFindView, "FindView"},
                                                        {ViewWork::kViewTouch, "ViewTouch"}};
      for (const auto& [work, workload] : views) {
        std::string name = BenchmarkName(workload, engine, layout, shape, "joint", false);
        auto* benchmark = benchmark::RegisterBenchmark(
            name.c_str(), [=](benchmark::State& state) { RunViews(state, layout, work); });
        Configure(benchmark, false);
      }
    }
  }
}

// The disk's own speed for the bytes of a get: a plain file holding every
// motion twice, frame-major (poses, then root positions) and joint-major
// (each joint's rotations over every frame), read with one pread per
// contiguous run into the output after the file is dropped from the page
// cache. `all` and `frames:400` read frame-major rows and their root
// positions (two runs), `joint` one joint-major column (one run): the least a
// cold get of those bytes can cost on this disk.
class DiskFloor {
 public:
  static Result<const DiskFloor*> Get() {
    static Result<DiskFloor*> made = Make();
    MOCAPDB_RETURN_IF_ERROR(made.status());
    return *made;
  }
  const std::string& path() const { return path_; }
  int fd() const { return fd_; }
  uint64_t FrameMajor(uint32_t motion) const { return uint64_t{motion} * kMotionBytes; }
  uint64_t Roots(uint32_t motion) const { return FrameMajor(motion) + kRotationBytes; }
  uint64_t JointMajor(uint32_t motion, uint32_t joint) const {
    return Roots(motion) + kRootBytes + uint64_t{joint} * kFrames * sizeof(Quat);
  }

 private:
  static constexpr uint64_t kRotationBytes = uint64_t{kFrames} * kJoints * sizeof(Quat);
  static constexpr uint64_t kRootBytes = uint64_t{kFrames} * sizeof(Vec3);
  static constexpr uint64_t kMotionBytes = 2 * kRotationBytes + kRootBytes;

  static Result<DiskFloor*> Make() {
    auto* floor = new DiskFloor;
    floor->path_ = BenchDirectory() + "/disk-floor.bin";
    floor->fd_ = ::open(floor->path_.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (floor->fd_ < 0) return Status::IOError(floor->path_ + ": " + std::strerror(errno));
    std::vector<std::byte> bytes(kMotionBytes);
    for (uint32_t m = 0; m < kMotions; ++m) {
      const Motion& motion = Motions().motions[m].motion;
      std::byte* at = bytes.data();
      std::memcpy(at, motion.rotations.data(), kRotationBytes);
      at += kRotationBytes;
      for (uint32_t f = 0; f < kFrames; ++f, at += sizeof(Vec3)) {
        Vec3 root = motion.RootPosition(f);
        std::memcpy(at, &root, sizeof(Vec3));
      }
      for (uint32_t j = 0; j < kJoints; ++j) {
        for (uint32_t f = 0; f < kFrames; ++f, at += sizeof(Quat)) {
          std::memcpy(at, &motion.rotation(f, j), sizeof(Quat));
        }
      }
      if (::pwrite(floor->fd_, bytes.data(), bytes.size(), floor->FrameMajor(m)) !=
          ssize_t(bytes.size())) {
        return Status::IOError(floor->path_ + ": pwrite: " + std::strerror(errno));
      }
    }
    return floor;
  }

  std::string path_;
  int fd_ = -1;
};

// How a floor benchmark reads a run of bytes from the dropped file.
enum class FloorRead {
  kOnePread,     // one pread of the run
  kPreads64k,    // 64 KiB preads in file order, the way an engine with 64 KiB pages reads a
                 // value: on a virtio disk the kernel's readahead then keeps several
                 // requests in flight
  kMapWillNeed,  // a fresh mapping advised as mocapdb's was before staged reads (MADV_RANDOM,
                 // the run MADV_WILLNEED), the run copied out of it: the cost of the map
};

Status ReadRun(int fd, std::byte* into, uint64_t bytes, uint64_t offset, FloorRead how) {
  if (how == FloorRead::kMapWillNeed) {
    const uint64_t start = offset / 4096 * 4096;
    const size_t length = size_t(offset + bytes - start);
    void* map = ::mmap(nullptr, length, PROT_READ, MAP_SHARED, fd, off_t(start));
    if (map == MAP_FAILED)
      return Status::IOError(std::string("disk floor mmap: ") + std::strerror(errno));
    ::madvise(map, length, MADV_RANDOM);
    ::madvise(map, length, MADV_WILLNEED);
    std::memcpy(into, static_cast<const std::byte*>(map) + (offset - start), bytes);
    ::munmap(map, length);
    return Status::Ok();
  }
  const uint64_t step = how == FloorRead::kPreads64k ? uint64_t{64} << 10 : bytes;
  for (uint64_t done = 0; done < bytes; done += step) {
    const uint64_t n = std::min(step, bytes - done);
    if (::pread(fd, into + done, n, off_t(offset + done)) != ssize_t(n)) {
      return Status::IOError(std::string("disk floor pread: ") + std::strerror(errno));
    }
  }
  return Status::Ok();
}

void RunDiskFloor(benchmark::State& state, const Part& part, FloorRead how) {
  static const Status possible = CheckColdRunsPossible(BenchDirectory());
  if (!possible.ok()) {
    state.SkipWithError(("cold run impossible: " + std::string(possible.message())).c_str());
    return;
  }
  Result<const DiskFloor*> floor = DiskFloor::Get();
  if (!floor.ok()) {
    state.SkipWithError(floor.status().ToString().c_str());
    return;
  }
  const std::vector<Probe> probes = part.probes();
  std::vector<std::byte> out(uint64_t{kFrames} * (kJoints * sizeof(Quat) + sizeof(Vec3)));
  uint64_t bytes = 0;
  size_t next = 0;
  for (auto _ : state) {
    const Probe& probe = probes[next];
    next = next + 1 == probes.size() ? 0 : next + 1;
    state.PauseTiming();
    Status status = DropPageCache({(*floor)->path()});
    state.ResumeTiming();
    const uint32_t frames = probe.frames.size();
    if (status.ok() && !probe.joints.empty()) {
      status = ReadRun((*floor)->fd(), out.data(), uint64_t{frames} * sizeof(Quat),
                       (*floor)->JointMajor(probe.motion, probe.joints[0]) +
                           uint64_t{probe.frames.begin} * sizeof(Quat),
                       how);
    } else if (status.ok()) {
      const uint64_t rows = uint64_t{frames} * kJoints * sizeof(Quat);
      status = ReadRun((*floor)->fd(), out.data(), rows,
                       (*floor)->FrameMajor(probe.motion) +
                           uint64_t{probe.frames.begin} * kJoints * sizeof(Quat),
                       how);
      if (status.ok() && part.root_positions) {
        status = ReadRun(
            (*floor)->fd(), out.data() + rows, uint64_t{frames} * sizeof(Vec3),
            (*floor)->Roots(probe.motion) + uint64_t{probe.frames.begin} * sizeof(Vec3), how);
      }
    }
    if (!status.ok()) {
      state.SkipWithError(status.ToString().c_str());
      break;
    }
    benchmark::DoNotOptimize(out.data());
    bytes += ProbeBytes(probe, kJoints, part.root_positions);
  }
  state.SetBytesProcessed(int64_t(bytes));
}

void RegisterDiskFloor() {
  const std::vector<Part> parts = {{"all", true, WholeProbes},
                                   {"joint", false, JointProbes},
                                   {Numbered("frames:", kRangeFrames), true, RangeProbes}};
  const std::pair<const char*, FloorRead> readers[] = {{"disk-pread", FloorRead::kOnePread},
                                                       {"disk-pread-64k", FloorRead::kPreads64k},
                                                       {"disk-map", FloorRead::kMapWillNeed}};
  for (const auto& [reader, how] : readers) {
    for (const Part& part : parts) {
      std::string name = "BM_ColdRead/" + std::string(reader) + "/floor/" +
                         ShapeName(kFrames, kJoints) + "/" + part.name + "/cold";
      auto* benchmark = benchmark::RegisterBenchmark(
          name.c_str(), [=](benchmark::State& state) { RunDiskFloor(state, part, how); });
      Configure(benchmark, true);
      ConfigureCold(benchmark);
    }
  }
}

// The bare transpose a frame-major get of joint-major columns must do: from a
// joint-major image in memory (every joint's rotations over every frame) into
// frame-major rows, two columns at a time over every frame (each row gets 32
// contiguous bytes per step), and the root positions copied; the same probes,
// bytes and output as `BM_Get/.../all/warm`. Of the plain loops tried (tiles of
// 8 to 128 frames in either loop order, one, two or four columns at a time;
// /tmp scratch program, 2026-12-18) this one was the fastest, 1.6-1.7x memcpy.
void RunTransposeFloor(benchmark::State& state) {
  struct Image {
    std::vector<Quat> joint_major;  // joint_major[j * kFrames + f]
    std::vector<Vec3> roots;
  };
  static const std::vector<Image> images = [] {
    std::vector<Image> made;
    for (const auto& entry : Motions().motions) {
      const Motion& motion = entry.motion;
      Image& image = made.emplace_back();
      image.joint_major.resize(size_t{kFrames} * kJoints);
      for (uint32_t j = 0; j < kJoints; ++j) {
        for (uint32_t f = 0; f < kFrames; ++f) {
          image.joint_major[size_t{j} * kFrames + f] = motion.rotation(f, j);
        }
      }
      for (uint32_t f = 0; f < kFrames; ++f) image.roots.push_back(motion.RootPosition(f));
    }
    return made;
  }();
  std::vector<Quat> rotations(size_t{kFrames} * kJoints);
  std::vector<Vec3> roots(kFrames);
  const std::vector<Probe> probes = WholeProbes();
  uint64_t bytes = 0;
  size_t next = 0;
  for (auto _ : state) {
    const Image& image = images[probes[next++ % probes.size()].motion];
    uint32_t j = 0;
    for (; j + 1 < kJoints; j += 2) {
      const Quat* a = image.joint_major.data() + size_t{j} * kFrames;
      const Quat* b = a + kFrames;
      for (uint32_t f = 0; f < kFrames; ++f) {
        Quat* row = rotations.data() + size_t{f} * kJoints + j;
        row[0] = a[f];
        row[1] = b[f];
      }
    }
    for (; j < kJoints; ++j) {
      const Quat* a = image.joint_major.data() + size_t{j} * kFrames;
      for (uint32_t f = 0; f < kFrames; ++f) rotations[size_t{f} * kJoints + j] = a[f];
    }
    std::memcpy(roots.data(), image.roots.data(), kFrames * sizeof(Vec3));
    benchmark::DoNotOptimize(rotations.data());
    benchmark::DoNotOptimize(roots.data());
    bytes += ProbeBytes(probes[0], kJoints, true);
  }
  state.SetBytesProcessed(int64_t(bytes));
}

void RegisterTransposeFloor() {
  const std::string name = "BM_Transpose/floor/" + ShapeName(kFrames, kJoints) + "/all/warm";
  Configure(benchmark::RegisterBenchmark(name.c_str(), RunTransposeFloor), false);
}

void RegisterValueGets() {
  Layout full;
  std::vector<uint32_t> motions;
  for (const Probe& probe : WholeProbes()) motions.push_back(probe.motion);
  for (const EngineVariant& engine : GetEngines()) {
    if (engine.store == "memcpy" || engine.store == "mocapdb") continue;
    std::string name =
        BenchmarkName("GetValue", engine, full, ShapeName(kFrames, kJoints), "all", false);
    auto* benchmark = benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& state) {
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
  mocapdb::bench::RegisterDiskFloor();
  mocapdb::bench::RegisterTransposeFloor();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
