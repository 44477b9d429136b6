// Where `mocapdb import` spends its time, against parsing alone, on the same
// shared BVH files (every file under ../shared/data/bvh/cmu-iclone and
// cmu-hahne) in the same run:
//
//   BM_ParseOnly/jobs:J     the importer's parallel parser (read + ReadBvh on J
//                           threads, results taken in order and dropped)
//   BM_ImportFiles/jobs:J   ImportFiles into a fresh database (FullAccess,
//                           uncompressed): the same parser, plus Put, the
//                           batched commits and the final fdatasync
//
// Wall time (UseRealTime): the work runs on J threads. Counters of
// BM_ImportFiles, in seconds per import, are ImportTimes (mocapdb/bulk_importer.h):
// read and parse summed over the parser threads; wait, put and commit of the
// storing thread. bytes_per_second counts BVH bytes.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "import/parallel_parser.h"
#include "mocapdb/bulk_importer.h"
#include "mocapdb/database.h"
#include "mocapdb/input_files.h"

namespace mocapdb::bench {
namespace {

std::vector<InputFile> SharedFiles() {
  std::filesystem::path root = std::filesystem::path(MOCAPDB_SHARED_DATA) / "bvh";
  if (const char* chosen = std::getenv("MOCAPDB_DATA"))
    root = std::filesystem::path(chosen) / "bvh";
  return CollectInputFiles({(root / "cmu-iclone").string(), (root / "cmu-hahne").string()},
                           kBvhExtensions, {KeyFrom::kPath, ""})
      .files;
}

uint64_t TotalBytes(const std::vector<InputFile>& files) {
  uint64_t bytes = 0;
  for (const InputFile& file : files) bytes += file.bytes;
  return bytes;
}

void BM_ParseOnly(benchmark::State& state) {
  const std::vector<InputFile> files = SharedFiles();
  if (files.empty()) return state.SkipWithError("no shared BVH files (set MOCAPDB_DATA)");
  const unsigned jobs = static_cast<unsigned>(state.range(0));
  for (auto _ : state) {
    internal::ParallelParser parser(files, jobs);
    for (size_t i = 0; i < files.size(); ++i) {
      Result<std::vector<FileMotion>> parsed = parser.Take(i);
      if (!parsed.ok()) return state.SkipWithError(parsed.status().ToString().c_str());
      benchmark::DoNotOptimize(parsed->front().motion.rotations.data());
    }
  }
  state.SetBytesProcessed(static_cast<int64_t>(TotalBytes(files) * state.iterations()));
  state.counters["files"] = static_cast<double>(files.size());
}

void BM_ImportFiles(benchmark::State& state) {
  const std::vector<InputFile> files = SharedFiles();
  if (files.empty()) return state.SkipWithError("no shared BVH files (set MOCAPDB_DATA)");
  // On a disk (bench/run sets MOCAPDB_BENCH_DIR): the commits' fdatasync is part of the cost.
  const char* bench_dir = std::getenv("MOCAPDB_BENCH_DIR");
  const std::filesystem::path dir =
      (bench_dir != nullptr ? std::filesystem::path(bench_dir)
                            : std::filesystem::temp_directory_path()) /
      ("mocapdb-import-bench-" + std::to_string(::getpid()));
  ImportTimes sum;
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    auto db = Database::Open((dir / "db.mocap").string(),
                             {.read_only = false, .create_if_missing = true});
    state.ResumeTiming();
    if (!db.ok()) return state.SkipWithError(db.status().ToString().c_str());
    ImportOptions options;
    options.jobs = static_cast<unsigned>(state.range(0));
    auto report = ImportFiles(db->get(), files, options);
    if (!report.ok()) return state.SkipWithError(report.status().ToString().c_str());
    if (!report->failures.empty()) return state.SkipWithError("a shared file failed to import");
    sum.read += report->times.read;
    sum.parse += report->times.parse;
    sum.wait += report->times.wait;
    sum.put += report->times.put;
    sum.commit += report->times.commit;
  }
  std::filesystem::remove_all(dir);
  const double n = static_cast<double>(state.iterations());
  state.SetBytesProcessed(static_cast<int64_t>(TotalBytes(files) * state.iterations()));
  state.counters["files"] = static_cast<double>(files.size());
  state.counters["read_s"] = sum.read / n;
  state.counters["parse_s"] = sum.parse / n;
  state.counters["wait_s"] = sum.wait / n;
  state.counters["put_s"] = sum.put / n;
  state.counters["commit_s"] = sum.commit / n;
}

BENCHMARK(BM_ParseOnly)
    ->ArgName("jobs")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_ImportFiles)
    ->ArgName("jobs")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
}  // namespace mocapdb::bench

BENCHMARK_MAIN();
