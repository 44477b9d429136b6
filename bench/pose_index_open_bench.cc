// Cold start of motion matching (issue 26, spec/features.md section 7): what
// PoseIndex::Open costs on a database of 3,076 generated motions of 325 frames
// (999,700 frames, 627k complete ones: the size of the public research set the
// issue names), warm (the file in the page cache, the Database open).
//
//   BM_PoseIndexOpen/stored          the stored index, committed right after the
//                                    state it was built from (no motion checked)
//   BM_PoseIndexOpen/stored_checked  the same after another commit: every
//                                    motion's stamp read and compared
//   BM_PoseIndexOpen/built_at_open   a database without the section: every
//                                    motion's features read and checked, the
//                                    index built (what Open did before)
//   BM_StagePoseIndex/unchanged      StagePoseIndex with every motion unchanged
//                                    (their features read, no pose)
//
// MOCAPDB_OPEN_BENCH_DIR keeps the generated databases between runs (default:
// the temporary directory).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/database.h"
#include "mocapdb/feature_store.h"
#include "mocapdb/pose_index.h"
#include "mocapdb/pose_index_store.h"

namespace mocapdb {
namespace {

constexpr uint32_t kMotions = 3076;
constexpr uint32_t kFrames = 325;

std::filesystem::path BenchDir() {
  const char* dir = std::getenv("MOCAPDB_OPEN_BENCH_DIR");
  return dir != nullptr ? std::filesystem::path(dir)
                        : std::filesystem::temp_directory_path() / "mocapdb-open-bench";
}

void OrDie(const Status& status) {
  if (!status.ok()) {
    std::fprintf(stderr, "pose_index_open_bench: %s\n", status.ToString().c_str());
    std::exit(1);
  }
}

// The motions with their features in `path`; with `stored`, the index too.
// `checked`: one more commit (a section) after the index, so Open checks stamps.
std::string Generated(const std::string& name, bool stored, bool checked) {
  std::filesystem::create_directories(BenchDir());
  const std::string path = (BenchDir() / name).string();
  if (std::filesystem::exists(path)) return path;
  const std::string partial = path + ".partial";
  std::filesystem::remove(partial);
  auto db = Database::Open(partial, {.read_only = false, .create_if_missing = true});
  OrDie(db.status());
  OrDie(StageFeatureSchema(db->get(), FeatureSchema::Default()));
  auto skeleton = synth::CmuLikeSkeleton();
  for (uint32_t i = 0; i < kMotions; ++i) {
    char key[32];
    std::snprintf(key, sizeof key, "synth_%04u", i);
    Motion motion = synth::GenerateMotion(skeleton, kFrames, 1 + i);
    OrDie((*db)->Put(key, motion, Layout{}));
    OrDie(StageMotionFeatures(db->get(), key, motion, FeatureSchema::Default()));
    if (i % 256 == 255) OrDie((*db)->Commit());
  }
  OrDie((*db)->Commit());
  if (stored) {
    OrDie(StagePoseIndex(db->get()).status());
    OrDie((*db)->Commit());
  }
  if (checked) {
    const std::byte note[1] = {std::byte{1}};
    OrDie((*db)->PutSection("bench.note", note));
    OrDie((*db)->Commit());
  }
  db->reset();
  std::filesystem::rename(partial, path);
  return path;
}

void BM_PoseIndexOpen(benchmark::State& state, bool stored, bool checked) {
  const std::string path = Generated(
      stored ? (checked ? "stored_checked.mocap" : "stored.mocap") : "without_index.mocap", stored,
      checked);
  auto db = Database::Open(path);
  OrDie(db.status());
  uint64_t rows = 0;
  for (auto _ : state) {
    auto index = PoseIndex::Open(**db);
    OrDie(index.status());
    if (stored && !(*index)->open_note().empty()) {
      OrDie(Status::InvalidArgument("the stored index was not used: " + (*index)->open_note()));
    }
    rows = (*index)->frame_count();
    benchmark::DoNotOptimize(index);
  }
  state.counters["rows"] = static_cast<double>(rows);
  state.counters["motions"] = kMotions;
}

void BM_StagePoseIndex(benchmark::State& state) {
  const std::string path = Generated("stored.mocap", true, false);
  const std::string copy = (BenchDir() / "stage.mocap").string();
  std::filesystem::copy_file(path, copy, std::filesystem::copy_options::overwrite_existing);
  auto db = Database::Open(copy, {.read_only = false});
  OrDie(db.status());
  uint64_t reused = 0;
  for (auto _ : state) {
    auto rebuild = StagePoseIndex(db->get());
    OrDie(rebuild.status());
    reused = rebuild->reused;
  }
  state.counters["reused"] = static_cast<double>(reused);
}

BENCHMARK_CAPTURE(BM_PoseIndexOpen, stored, true, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PoseIndexOpen, stored_checked, true, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PoseIndexOpen, built_at_open, false, false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_StagePoseIndex)
    ->Name("BM_StagePoseIndex/unchanged")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
}  // namespace mocapdb

BENCHMARK_MAIN();
