#include "bench/baselines/harness.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>

#include "bench/baselines/fragment_motion_store.h"
#include "bench/baselines/page_cache.h"

namespace mocapdb::bench {
namespace {

constexpr int kWarmRepetitions = 5;

// Removes the benchmark directory at exit when the harness made it.
struct OwnedDirectory {
  std::string path;
  bool owned = false;
  ~OwnedDirectory() {
    std::error_code ignored;
    if (owned) std::filesystem::remove_all(path, ignored);
  }
};

struct OpenedStore {
  std::string id;
  std::string directory;
  std::unique_ptr<MotionStore> store;
};

OpenedStore& CurrentStore() {
  static OpenedStore current;
  return current;
}

void CloseCurrentStore() {
  OpenedStore& current = CurrentStore();
  current.store.reset();
  std::error_code ignored;
  if (!current.directory.empty()) std::filesystem::remove_all(current.directory, ignored);
  current = OpenedStore{};
}

std::string LayoutId(const Layout& layout) { return LayoutName(layout); }

uint64_t RecordCount(const Dataset& dataset, const Layout& layout) {
  uint64_t records = 0;
  for (const StoredMotion& stored : dataset.motions) {
    records +=
        1 + FragmentCount(layout, stored.motion.frame_count, uint32_t(stored.motion.joint_count()));
  }
  return records;
}

Status BuildStore(const Dataset& dataset, const std::string& name, const Layout& layout,
                  OpenedStore* opened) {
  opened->directory = BenchDirectory() + "/" + dataset.name + "-" + name + "-" + LayoutId(layout);
  std::filesystem::create_directories(opened->directory);
  StoreSizing sizing{dataset.PoseBytes(), RecordCount(dataset, layout)};
  MOCAPDB_ASSIGN_OR_RETURN(opened->store, CreateStore(name, opened->directory, sizing));
  for (const StoredMotion& stored : dataset.motions) {
    MOCAPDB_RETURN_IF_ERROR(opened->store->Put(stored.key, stored.motion, layout));
  }
  MOCAPDB_RETURN_IF_ERROR(opened->store->Commit());
  return opened->store->Reopen();
}

std::string SettingsLabel(const MotionStore& store) {
  StoreSettings settings = store.Settings();
  std::string label;
  if (settings.page_bytes != 0) label += "page=" + std::to_string(settings.page_bytes) + "B ";
  if (settings.cache_bytes != 0) {
    label += "cache=" + std::to_string(settings.cache_bytes >> 20) + "MiB ";
  }
  label += "db=" + std::to_string(FileBytes(store.Files()) >> 10) + "KiB";
  return label;
}

const Status& ColdRunsPossible() {
  static const Status status = CheckColdRunsPossible(BenchDirectory());
  return status;
}

}  // namespace

uint64_t Dataset::PoseBytes() const {
  uint64_t bytes = 0;
  for (const StoredMotion& stored : motions) {
    bytes += uint64_t{stored.motion.frame_count} *
             (stored.motion.joint_count() * sizeof(Quat) + sizeof(Vec3));
  }
  return bytes;
}

const Dataset& GetDataset(const std::string& name, const std::function<Dataset()>& make) {
  static std::map<std::string, std::unique_ptr<Dataset>> datasets;
  std::unique_ptr<Dataset>& slot = datasets[name];
  if (!slot) {
    slot = std::make_unique<Dataset>(make());
    slot->name = name;
  }
  return *slot;
}

std::filesystem::path SharedDataDir() {
  if (const char* env = std::getenv("MOCAPDB_DATA")) return env;
  return MOCAPDB_SHARED_DATA;
}

const std::string& BenchDirectory() {
  static OwnedDirectory directory = [] {
    OwnedDirectory made;
    if (const char* chosen = std::getenv("MOCAPDB_BENCH_DIR"); chosen && *chosen) {
      made.path = chosen;
      std::filesystem::create_directories(made.path);
      return made;
    }
    made.path = "/var/tmp/mocapdb-bench-" + std::to_string(::getpid());
    std::filesystem::create_directories(made.path);
    made.owned = true;
    return made;
  }();
  return directory.path;
}

Result<MotionStore*> OpenStore(const Dataset& dataset, const std::string& store,
                               const Layout& layout) {
  std::string id = dataset.name + "/" + store + "/" + LayoutId(layout);
  OpenedStore& current = CurrentStore();
  if (current.id == id && current.store) return current.store.get();
  CloseCurrentStore();
  Status built = BuildStore(dataset, store, layout, &current);
  if (!built.ok()) {
    CloseCurrentStore();
    return built.WithContext("building " + id);
  }
  current.id = id;
  return current.store.get();
}

uint64_t ProbeBytes(const Probe& probe, uint32_t joint_count, bool root_positions) {
  uint64_t joints = probe.joints.empty() ? joint_count : probe.joints.size();
  return uint64_t{probe.frames.size()} *
         (joints * sizeof(Quat) + (root_positions ? sizeof(Vec3) : 0));
}

std::string CompareWithSource(const Motion& motion, const Probe& probe, PoseOrder order,
                              const PoseBuffer& out) {
  uint32_t width =
      probe.joints.empty() ? uint32_t(motion.joint_count()) : uint32_t(probe.joints.size());
  uint32_t frames = probe.frames.size();
  auto at = [&](uint32_t row, uint32_t k) {
    return order == PoseOrder::kFrameMajor ? size_t{row} * width + k : size_t{k} * frames + row;
  };
  for (uint32_t row = 0; row < probe.frames.size(); ++row) {
    uint32_t frame = probe.frames.begin + row;
    if (!out.root_positions.empty() && !(out.root_positions[row] == motion.RootPosition(frame))) {
      return "root position of frame " + std::to_string(frame) + " differs";
    }
    for (uint32_t k = 0; k < width && !out.rotations.empty(); ++k) {
      uint32_t joint = probe.joints.empty() ? k : probe.joints[k];
      if (!(out.rotations[at(row, k)] == motion.rotation(frame, joint))) {
        return "rotation of joint " + std::to_string(joint) + " at frame " + std::to_string(frame) +
               " differs";
      }
    }
  }
  return {};
}

void RunGets(benchmark::State& state, const GetWorkload& workload) {
  if (workload.cold && !ColdRunsPossible().ok()) {
    state.SkipWithError(
        ("cold run impossible: " + std::string(ColdRunsPossible().message())).c_str());
    return;
  }
  Result<MotionStore*> opened =
      OpenStore(*workload.dataset, workload.engine.store, workload.layout);
  if (!opened.ok()) {
    state.SkipWithError(opened.status().ToString().c_str());
    return;
  }
  MotionStore& store = **opened;
  const std::vector<StoredMotion>& motions = workload.dataset->motions;

  size_t rotation_capacity = 0;
  size_t frame_capacity = 0;
  for (const Probe& probe : workload.probes) {
    const Motion& motion = motions[probe.motion].motion;
    size_t joints = probe.joints.empty() ? motion.joint_count() : probe.joints.size();
    rotation_capacity = std::max(rotation_capacity, probe.frames.size() * joints);
    frame_capacity = std::max<size_t>(frame_capacity, probe.frames.size());
  }
  std::vector<Quat> rotations(rotation_capacity);
  std::vector<Vec3> root_positions(workload.root_positions ? frame_capacity : 0);

  auto make_call = [&](const Probe& probe, GetRequest* request, PoseBuffer* out) {
    const Motion& motion = motions[probe.motion].motion;
    size_t joints = probe.joints.empty() ? motion.joint_count() : probe.joints.size();
    request->frames = probe.frames;
    request->joints = probe.joints;
    request->verify_checksums = workload.engine.verify;
    request->order = workload.order;
    out->rotations = std::span<Quat>(rotations.data(), probe.frames.size() * joints);
    out->root_positions =
        std::span<Vec3>(root_positions.data(), workload.root_positions ? probe.frames.size() : 0);
  };

  bool floor_only = workload.engine.store == "memcpy";
  // Poisoned first, so a get that leaves part of the buffer unwritten fails.
  const Quat poison{-9.0f, -9.0f, -9.0f, -9.0f};
  for (const Probe& probe : workload.probes) {
    std::fill(rotations.begin(), rotations.end(), poison);
    std::fill(root_positions.begin(), root_positions.end(), Vec3{-9.0f, -9.0f, -9.0f});
    GetRequest request;
    PoseBuffer out;
    make_call(probe, &request, &out);
    Status status = store.Get(motions[probe.motion].key, request, out);
    std::string difference =
        status.ok() && !(floor_only && !probe.joints.empty())
            ? CompareWithSource(motions[probe.motion].motion, probe, workload.order, out)
            : std::string();
    if (!status.ok() || !difference.empty()) {
      std::string why = status.ok() ? "wrong data: " + difference : status.ToString();
      state.SkipWithError(why.c_str());
      return;
    }
  }

  uint64_t bytes = 0;
  size_t next = 0;
  for (auto _ : state) {
    const Probe& probe = workload.probes[next];
    next = next + 1 == workload.probes.size() ? 0 : next + 1;
    if (workload.cold) {
      state.PauseTiming();
      Status reopened = store.Reopen();
      Status dropped = reopened.ok() ? DropPageCache(store.Files()) : reopened;
      state.ResumeTiming();
      if (!dropped.ok()) {
        state.SkipWithError(dropped.ToString().c_str());
        break;
      }
    }
    GetRequest request;
    PoseBuffer out;
    make_call(probe, &request, &out);
    Status status = store.Get(motions[probe.motion].key, request, out);
    if (!status.ok()) {
      state.SkipWithError(status.ToString().c_str());
      break;
    }
    benchmark::DoNotOptimize(rotations.data());
    benchmark::ClobberMemory();
    bytes += ProbeBytes(probe, uint32_t(motions[probe.motion].motion.joint_count()),
                        workload.root_positions);
  }
  state.SetBytesProcessed(int64_t(bytes));
  state.SetLabel(SettingsLabel(store));
}

void RunValueGets(benchmark::State& state, const Dataset& dataset, const std::string& store,
                  const Layout& layout, const std::vector<uint32_t>& motions) {
  Result<MotionStore*> opened = OpenStore(dataset, store, layout);
  if (!opened.ok()) {
    state.SkipWithError(opened.status().ToString().c_str());
    return;
  }
  auto* fragment_store = dynamic_cast<FragmentMotionStore*>(*opened);
  if (fragment_store == nullptr) {
    state.SkipWithError("not a key-value baseline");
    return;
  }
  FragmentStore& values = fragment_store->fragments();
  std::vector<std::byte> buffer;
  for (uint32_t motion : motions) {
    Result<size_t> size = values.GetInto(dataset.motions[motion].key, {});
    if (!size.ok()) {
      state.SkipWithError(size.status().ToString().c_str());
      return;
    }
    buffer.resize(std::max(buffer.size(), *size));
  }
  for (uint32_t motion : motions) {
    Result<size_t> warmed = values.GetInto(dataset.motions[motion].key, buffer);
    if (!warmed.ok()) {
      state.SkipWithError(warmed.status().ToString().c_str());
      return;
    }
  }
  uint64_t bytes = 0;
  size_t next = 0;
  for (auto _ : state) {
    Result<size_t> size = values.GetInto(dataset.motions[motions[next]].key, buffer);
    next = next + 1 == motions.size() ? 0 : next + 1;
    if (!size.ok()) {
      state.SkipWithError(size.status().ToString().c_str());
      break;
    }
    benchmark::DoNotOptimize(buffer.data());
    benchmark::ClobberMemory();
    bytes += *size;
  }
  state.SetBytesProcessed(int64_t(bytes));
  state.SetLabel(SettingsLabel(**opened));
}

benchmark::internal::Benchmark* Configure(benchmark::internal::Benchmark* benchmark, bool cold,
                                          int cold_iterations) {
  benchmark->UseRealTime()->Unit(benchmark::kMicrosecond);
  if (cold) return benchmark->Iterations(cold_iterations);
  // The other helpers' builds share the two cores: the least of a few short
  // repetitions is the least disturbed estimate of a warm get.
  return benchmark->Repetitions(kWarmRepetitions)
      ->ReportAggregatesOnly(true)
      ->ComputeStatistics("min", [](const std::vector<double>& values) {
        return *std::min_element(values.begin(), values.end());
      });
}

void RegisterGetBenchmark(const std::string& name, const EngineVariant& engine,
                          const Layout& layout, bool cold, std::function<const Dataset&()> dataset,
                          std::function<std::vector<Probe>()> probes) {
  auto* benchmark = benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& state) {
    GetWorkload workload;
    workload.dataset = &dataset();
    workload.engine = engine;
    workload.layout = layout;
    workload.cold = cold;
    workload.probes = probes();
    RunGets(state, workload);
  });
  Configure(benchmark, cold);
}

int RunBenchmarkProgram(int argc, char** argv, void (*register_benchmarks)()) {
  benchmark::Initialize(&argc, argv);
  register_benchmarks();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

std::string BenchmarkName(std::string_view workload, const EngineVariant& engine,
                          const Layout& layout, const std::string& shape, const std::string& part) {
  std::string name = "BM_";
  name.append(workload).append("/").append(engine.name).append("/");
  name.append(engine.store == "memcpy" ? "floor" : PaperName(layout));
  if (layout.compression == Compression::kZstd) name.append("+zstd");
  return name.append("/").append(shape).append("/").append(part);
}

std::string BenchmarkName(std::string_view workload, const EngineVariant& engine,
                          const Layout& layout, const std::string& shape, const std::string& part,
                          bool cold) {
  return BenchmarkName(workload, engine, layout, shape, part) + (cold ? "/cold" : "/warm");
}

std::string Numbered(std::string_view prefix, uint64_t number) {
  std::string text(prefix);
  return text.append(std::to_string(number));
}

std::string ShapeName(uint32_t frames, uint32_t joints) {
  return std::to_string(frames) + "x" + std::to_string(joints);
}

uint64_t ProbeRandom::Next() {
  uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace mocapdb::bench
