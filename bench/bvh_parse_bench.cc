// BVH parsing plus conversion to quaternions (ReadBvh on text in memory), in
// bytes of BVH text per second, one thread. Target: >= 150 MB/s per core on the
// shared CMU files. Files are read into memory before timing; the number is the
// parser's, not the disk's.
//
// Workloads:
//   BM_ReadBvh/cmu_hahne    the 5 classic CMU conversions (31 joints, 96 values a line)
//   BM_ReadBvh/cmu_iclone   the 56 iClone CMU files (99 joints, 300 values a line)
//   BM_ReadBvh/synthetic    generated CMU-like text (runs without ../shared/data)
//   BM_FromCharsFloor       only std::from_chars over the same numbers: the floor
//                           any from_chars-based parser stands on
#include <benchmark/benchmark.h>

#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/baselines/harness.h"
#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/bvh_reader.h"
#include "mocapdb/bvh_writer.h"

namespace {

std::vector<std::string> LoadFiles(const std::string& folder) {
  std::vector<std::string> texts;
  std::filesystem::path dir = mocapdb::bench::SharedDataDir() / "bvh" / folder;
  std::error_code error;
  if (!std::filesystem::is_directory(dir, error)) return texts;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.path().extension() != ".bvh") continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::ostringstream buffer;
    buffer << in.rdbuf();
    texts.push_back(buffer.str());
  }
  return texts;
}

const std::vector<std::string>& Corpus(const std::string& name) {
  static std::vector<std::string> hahne = LoadFiles("cmu-hahne");
  static std::vector<std::string> iclone = LoadFiles("cmu-iclone");
  static std::vector<std::string> synthetic = [] {
    std::vector<std::string> texts(4);
    for (size_t i = 0; i < texts.size(); ++i) {
      mocapdb::Motion motion =
          mocapdb::synth::GenerateMotion(mocapdb::synth::CmuLikeSkeleton(), 2000, i + 1);
      (void)mocapdb::WriteBvh(motion, mocapdb::FrameRange{0, motion.frame_count}, &texts[i]);
    }
    return texts;
  }();
  if (name == "cmu-hahne") return hahne;
  if (name == "cmu-iclone") return iclone;
  return synthetic;
}

int64_t TotalBytes(const std::vector<std::string>& texts) {
  int64_t bytes = 0;
  for (const std::string& text : texts) bytes += static_cast<int64_t>(text.size());
  return bytes;
}

void BM_ReadBvh(benchmark::State& state, const std::string& name) {
  const std::vector<std::string>& texts = Corpus(name);
  if (texts.empty()) {
    state.SkipWithError(("no BVH files under ../shared/data/bvh/" + name).c_str());
    return;
  }
  int64_t frames = 0;
  for (auto _ : state) {
    for (const std::string& text : texts) {
      auto document = mocapdb::ReadBvh(text);
      if (!document.ok()) {
        state.SkipWithError(std::string(document.status().message()).c_str());
        return;
      }
      frames += document->motion.frame_count;
      benchmark::DoNotOptimize(document->motion.rotations.data());
    }
  }
  state.SetBytesProcessed(state.iterations() * TotalBytes(texts));
  state.counters["files"] = static_cast<double>(texts.size());
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}

// Every whitespace-separated token after MOTION's Frame Time line through
// std::from_chars into one double, nothing else: no structure, no storage.
void BM_FromCharsFloor(benchmark::State& state) {
  const std::vector<std::string>& texts = Corpus("cmu-iclone");
  if (texts.empty()) {
    state.SkipWithError("no BVH files under ../shared/data/bvh/cmu-iclone");
    return;
  }
  std::vector<std::string_view> data;
  for (const std::string& text : texts) {
    size_t at = text.find("Frame Time:");
    at = text.find('\n', at);
    data.push_back(std::string_view(text).substr(at + 1));
  }
  int64_t bytes = 0;
  for (std::string_view d : data) bytes += static_cast<int64_t>(d.size());
  for (auto _ : state) {
    double sum = 0.0;
    for (std::string_view d : data) {
      const char* p = d.data();
      const char* end = p + d.size();
      while (p != end) {
        while (p != end && (*p == ' ' || *p == '\n' || *p == '\r' || *p == '\t')) ++p;
        if (p == end) break;
        double value = 0.0;
        auto result = std::from_chars(p, end, value);
        sum += value;
        p = result.ptr == p ? p + 1 : result.ptr;
      }
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetBytesProcessed(state.iterations() * bytes);
}

BENCHMARK_CAPTURE(BM_ReadBvh, cmu_hahne, std::string("cmu-hahne"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadBvh, cmu_iclone, std::string("cmu-iclone"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadBvh, synthetic, std::string("synthetic"))->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FromCharsFloor)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
