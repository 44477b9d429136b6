// Import: BVH files into each store, and a generated corpus of the paper's size
// (CMU's 2,548 motions) into each store; throughput and resulting size.
//
//   BM_Import/<engine>/<layout>/cmu-files/bvh        parse every shared CMU BVH file
//                                                    and put it (bytes = BVH bytes)
//   BM_Import/<engine>/<layout>/generated-2548/put   put pre-generated motions
//                                                    (bytes = pose bytes)
// Counters: motions, frames, input_bytes, db_bytes, db_per_input (size ratio).
// Each store starts empty in a fresh directory; the time includes the final
// commit (fsync or the engine's sync). mocapdb is also imported with zstd.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bench/baselines/harness.h"
#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/bvh_reader.h"

namespace mocapdb::bench {
namespace {

constexpr uint32_t kGeneratedMotions = 2548;

std::vector<std::string> CmuFiles() {
  std::vector<std::string> files;
  std::filesystem::path root = std::filesystem::path(MOCAPDB_SHARED_DATA) / "bvh";
  if (const char* chosen = std::getenv("MOCAPDB_DATA"))
    root = std::filesystem::path(chosen) / "bvh";
  for (const char* folder : {"cmu-iclone", "cmu-hahne"}) {
    std::error_code error;
    for (auto it = std::filesystem::recursive_directory_iterator(root / folder, error);
         !error && it != std::filesystem::recursive_directory_iterator(); it.increment(error)) {
      if (it->is_regular_file() && it->path().extension() == ".bvh") {
        files.push_back(it->path().string());
      }
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// CMU's motions run from a few seconds to minutes; these are kept short (40 to
// 200 frames, mean 120) so that every engine imports the 2,548 within the
// run's time budget. The count of entries is the paper's; the bytes are not.
Dataset MakeGenerated() {
  Dataset dataset;
  auto skeleton = synth::CmuLikeSkeleton();
  ProbeRandom random(2548);
  for (uint32_t i = 0; i < kGeneratedMotions; ++i) {
    uint32_t frames = 40 + random.Below(161);
    dataset.motions.push_back(
        {Numbered("gen-", i), synth::GenerateMotion(skeleton, frames, 90000 + i)});
  }
  return dataset;
}

struct ImportTally {
  uint64_t motions = 0;
  uint64_t frames = 0;
  uint64_t input_bytes = 0;
};

// A directory for one import, emptied before each iteration and removed with
// everything in it at the end. Declared before the store it holds, so the
// store is closed first.
class ImportDirectory {
 public:
  explicit ImportDirectory(std::string path) : path_(std::move(path)) {}
  ~ImportDirectory() { Clear(); }
  ImportDirectory(const ImportDirectory&) = delete;
  ImportDirectory& operator=(const ImportDirectory&) = delete;

  // An empty store `store` in the emptied directory.
  Result<std::unique_ptr<MotionStore>> FreshStore(const std::string& store,
                                                  const StoreSizing& sizing) {
    Clear();
    std::filesystem::create_directories(path_);
    return CreateStore(store, path_, sizing);
  }

 private:
  void Clear() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  std::string path_;
};

void Finish(benchmark::State& state, const ImportTally& tally, MotionStore& store) {
  uint64_t db_bytes = FileBytes(store.Files());
  state.SetBytesProcessed(int64_t(tally.input_bytes * state.iterations()));
  state.counters["motions"] = double(tally.motions);
  state.counters["frames"] = double(tally.frames);
  state.counters["input_bytes"] = double(tally.input_bytes);
  state.counters["db_bytes"] = double(db_bytes);
  state.counters["db_per_input"] = tally.input_bytes ? double(db_bytes) / tally.input_bytes : 0;
}

// The timed import: each iteration creates an empty store `store_name` in
// `directory` (not timed), then `put_all` puts the motions into it and counts
// them in *tally, then the store commits. Skips at the first error.
void RunImports(benchmark::State& state, const std::string& store_name, const StoreSizing& sizing,
                ImportDirectory& directory, uint64_t input_bytes,
                const std::function<Status(MotionStore&, ImportTally*)>& put_all) {
  std::unique_ptr<MotionStore> store;
  ImportTally tally;
  for (auto _ : state) {
    state.PauseTiming();
    store.reset();
    Result<std::unique_ptr<MotionStore>> created = directory.FreshStore(store_name, sizing);
    state.ResumeTiming();
    if (!created.ok()) {
      state.SkipWithError(created.status().ToString().c_str());
      return;
    }
    store = std::move(created).value();
    tally = ImportTally{};
    Status status = put_all(*store, &tally);
    if (status.ok()) status = store->Commit();
    if (!status.ok()) {
      state.SkipWithError(status.ToString().c_str());
      return;
    }
    tally.input_bytes = input_bytes;
  }
  Finish(state, tally, *store);
}

void ImportCmuFiles(benchmark::State& state, const std::string& store_name, const Layout& layout) {
  std::vector<std::string> files = CmuFiles();
  if (files.empty()) {
    state.SkipWithError("no CMU BVH files under ../shared/data/bvh (set MOCAPDB_DATA)");
    return;
  }
  uint64_t bvh_bytes = 0;
  for (const std::string& file : files) bvh_bytes += std::filesystem::file_size(file);
  StoreSizing sizing{bvh_bytes, files.size() * 64};
  ImportDirectory directory(BenchDirectory() + "/import-cmu-" + store_name);
  RunImports(
      state, store_name, sizing, directory, bvh_bytes, [&](MotionStore& store, ImportTally* tally) {
        for (const std::string& file : files) {
          MOCAPDB_ASSIGN_OR_RETURN(BvhDocument document, ReadBvhFile(file));
          MOCAPDB_RETURN_IF_ERROR(
              store.Put(std::filesystem::path(file).stem().string(), document.motion, layout));
          ++tally->motions;
          tally->frames += document.motion.frame_count;
        }
        return Status::Ok();
      });
}

void ImportGenerated(benchmark::State& state, const std::string& store_name, const Layout& layout) {
  const Dataset& corpus = GetDataset("generated-2548", MakeGenerated);
  StoreSizing sizing{corpus.PoseBytes(), corpus.motions.size() * 64};
  ImportDirectory directory(BenchDirectory() + "/import-generated-" + store_name);
  RunImports(state, store_name, sizing, directory, corpus.PoseBytes(),
             [&](MotionStore& store, ImportTally* tally) {
               for (const StoredMotion& stored : corpus.motions) {
                 MOCAPDB_RETURN_IF_ERROR(store.Put(stored.key, stored.motion, layout));
                 ++tally->motions;
                 tally->frames += stored.motion.frame_count;
               }
               return Status::Ok();
             });
}

void Register() {
  Layout full;
  Layout full_zstd = full;
  full_zstd.compression = Compression::kZstd;
  std::vector<std::pair<EngineVariant, Layout>> imports;
  for (const EngineVariant& engine : GetEngines()) {
    if (engine.store == "memcpy" || engine.verify) continue;
    imports.push_back({engine, full});
    if (engine.store == "mocapdb") imports.push_back({engine, full_zstd});
  }
  using ImportFn = void (*)(benchmark::State&, const std::string&, const Layout&);
  auto register_imports = [&](const char* shape, const char* part, ImportFn run) {
    for (const auto& [engine, layout] : imports) {
      std::string name = BenchmarkName("Import", engine, layout, shape, part);
      benchmark::RegisterBenchmark(
          name.c_str(), [=](benchmark::State& state) { run(state, engine.store, layout); })
          ->Iterations(1)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
    }
  };
  register_imports("cmu-files", "bvh", ImportCmuFiles);
  register_imports("generated-2548", "put", ImportGenerated);
}

}  // namespace
}  // namespace mocapdb::bench

int main(int argc, char** argv) {
  return mocapdb::bench::RunBenchmarkProgram(argc, argv, mocapdb::bench::Register);
}
