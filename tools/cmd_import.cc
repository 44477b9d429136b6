// mocapdb import: BVH files into a database, parsed in parallel, put in order,
// committed in batches.
#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/bvh_reader.h"
#include "tools/args.h"
#include "tools/command.h"
#include "tools/progress.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb import DB FILES_OR_DIRS... [--mode MODE] [--compress C] [--jobs N]\n"
    "                      [--replace]\n"
    "\n"
    "Reads BVH files (directories are searched recursively for *.bvh) and stores\n"
    "each motion in DB (created if missing) under its file stem as key.\n"
    "\n"
    "  --mode MODE     full (default), frame:P, joint or joint-frame:P; the paper's\n"
    "                  FullAccess, ByFrame:P, ByJoint, ByJointAndFrame:P work too\n"
    "  --compress C    none (default), zstd or zstd:LEVEL (1-22)\n"
    "  --jobs N        parser threads (default: the number of CPUs)\n"
    "  --replace       replace motions whose key is already stored (otherwise they\n"
    "                  are reported and skipped)\n"
    "\n"
    "A progress bar (files, MB, rate, ETA) is drawn when stderr is a terminal. A file\n"
    "that cannot be read is reported with its error and skipped; the rest are\n"
    "imported. Exit status: 0 if every file was imported, 1 if any failed or the\n"
    "database cannot be written, 2 on a usage error.\n";

// Motions are committed after this many bytes of BVH text, or after this many
// files or a quarter of the motions already stored, whichever is more: a kill
// loses at most one batch and memory stays bounded, while the batches grow
// with the database so that the metadata every commit rewrites (spec/limits.md)
// adds up to a few times its final size instead of growing with the square of
// the motion count.
constexpr uint64_t kBatchBytes = uint64_t{64} << 20;
constexpr size_t kMinBatchFiles = 256;
constexpr uint64_t kBatchFractionOfStored = 4;

struct Input {
  std::filesystem::path path;
  uint64_t bytes = 0;
};

Result<std::vector<Input>> CollectInputs(const std::vector<std::string>& names) {
  std::vector<Input> inputs;
  for (const std::string& name : names) {
    std::error_code error;
    if (std::filesystem::is_directory(name, error)) {
      std::vector<std::filesystem::path> found;
      for (auto it = std::filesystem::recursive_directory_iterator(name, error);
           !error && it != std::filesystem::recursive_directory_iterator(); it.increment(error)) {
        std::string extension = it->path().extension().string();
        std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
        if (it->is_regular_file() && extension == ".bvh") found.push_back(it->path());
      }
      if (error) return Status::IOError(name + ": " + error.message());
      std::sort(found.begin(), found.end());
      for (const auto& path : found) inputs.push_back(Input{path, 0});
    } else if (std::filesystem::exists(name, error)) {
      inputs.push_back(Input{name, 0});
    } else {
      return Status::NotFound(name + ": no such file or directory");
    }
  }
  for (Input& input : inputs) {
    std::error_code error;
    uint64_t size = std::filesystem::file_size(input.path, error);
    input.bytes = error ? 0 : size;
  }
  return inputs;
}

// Parses inputs on `jobs` threads, at most `window` files ahead of the consumer.
class ParallelParser {
 public:
  ParallelParser(const std::vector<Input>& inputs, unsigned jobs)
      : inputs_(inputs), results_(inputs.size()), window_(2 * size_t{jobs} + 2) {
    for (unsigned i = 0; i < jobs; ++i) threads_.emplace_back([this] { Work(); });
  }
  ~ParallelParser() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    ready_.notify_all();
    for (std::thread& thread : threads_) thread.join();
  }

  // The parse of input i, in order; i must be consumed in increasing order.
  Result<BvhDocument> Take(size_t i) {
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait(lock, [&] { return results_[i].has_value(); });
    Result<BvhDocument> result = std::move(*results_[i]);
    results_[i].reset();
    consumed_ = i + 1;
    ready_.notify_all();
    return result;
  }

 private:
  void Work() {
    for (;;) {
      size_t i;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [&] { return stop_ || (next_ < inputs_.size() && next_ < consumed_ + window_); });
        if (stop_ || next_ >= inputs_.size()) return;
        i = next_++;
      }
      Result<BvhDocument> parsed = ReadBvhFile(inputs_[i].path.string());
      std::lock_guard<std::mutex> lock(mutex_);
      results_[i] = std::move(parsed);
      ready_.notify_all();
    }
  }

  const std::vector<Input>& inputs_;
  std::vector<std::optional<Result<BvhDocument>>> results_;
  size_t window_;
  size_t next_ = 0;
  size_t consumed_ = 0;
  bool stop_ = false;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::vector<std::thread> threads_;
};

int RunImport(const std::vector<std::string>& argv) {
  Args args({"replace"}, {"mode", "compress", "jobs"});
  if (auto exit = ParseArgsOrExit("import", kUsage, argv, &args)) return *exit;
  if (args.positional().size() < 2) return UsageError("import", "expected DB and FILES_OR_DIRS", kUsage);
  auto layout = ParseAccessMode(args.Value("mode").value_or("full"));
  if (!layout.ok()) return UsageError("import", std::string(layout.status().message()), kUsage);
  if (Status status = ParseCompression(args.Value("compress").value_or("none"), &*layout); !status.ok()) {
    return UsageError("import", std::string(status.message()), kUsage);
  }
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  if (auto text = args.Value("jobs")) {
    auto parsed = ParseUnsigned(*text, "--jobs");
    if (!parsed.ok() || *parsed == 0 || *parsed > 256) {
      return UsageError("import", "--jobs " + *text + ": expected 1 to 256", kUsage);
    }
    jobs = static_cast<unsigned>(*parsed);
  }
  const std::string& db_path = args.positional()[0];
  auto inputs = CollectInputs({args.positional().begin() + 1, args.positional().end()});
  if (!inputs.ok()) return Fail("import", inputs.status());

  auto db = Database::Open(db_path, {.read_only = false, .create_if_missing = true});
  if (!db.ok()) return Fail("import", db.status());

  uint64_t total_bytes = 0;
  for (const Input& input : *inputs) total_bytes += input.bytes;
  ProgressBar progress(inputs->size(), total_bytes);
  ParallelParser parser(*inputs, jobs);
  std::map<std::string, std::string> seen;  // key -> the file it came from
  const uint64_t stored_before = (*db)->Stats().motion_count;
  uint64_t motions = 0, frames = 0, bytes_in = 0, done_bytes = 0, batch_bytes = 0;
  size_t batch_files = 0;
  std::vector<std::string> failures;
  auto report = [&](const std::string& message) {
    progress.Clear();
    std::fprintf(stderr, "mocapdb import: %s\n", message.c_str());
    failures.push_back(message);
  };
  for (size_t i = 0; i < inputs->size(); ++i) {
    const Input& input = (*inputs)[i];
    Result<BvhDocument> parsed = parser.Take(i);
    done_bytes += input.bytes;
    std::string key = input.path.stem().string();
    if (!parsed.ok()) {
      report(std::string(parsed.status().message()) + " (skipped)");
    } else if (auto it = seen.find(key); it != seen.end()) {
      report(input.path.string() + ": key '" + key + "' is already taken by " + it->second +
             " (skipped)");
    } else {
      Status put = (*db)->Put(key, parsed->motion, *layout, args.Has("replace"));
      if (!put.ok()) {
        report(std::string(put.message()) + " (" + input.path.string() + " skipped)");
      } else {
        seen.emplace(key, input.path.string());
        ++motions;
        frames += parsed->motion.frame_count;
        bytes_in += input.bytes;
        batch_bytes += input.bytes;
        ++batch_files;
      }
    }
    const uint64_t batch_limit =
        std::max<uint64_t>(kMinBatchFiles, (stored_before + motions) / kBatchFractionOfStored);
    if (batch_bytes >= kBatchBytes || batch_files >= batch_limit) {
      if (Status status = (*db)->Commit(); !status.ok()) return Fail("import", status);
      batch_bytes = 0;
      batch_files = 0;
    }
    progress.Update(i + 1, done_bytes);
  }
  if (Status status = (*db)->Commit(); !status.ok()) return Fail("import", status);
  progress.Clear();
  DatabaseStats stats = (*db)->Stats();
  std::printf("imported %llu motions (%llu frames) from %zu files as %s: %s of BVH in, database %s "
              "(%s, %.3f of the BVH text)\n",
              static_cast<unsigned long long>(motions), static_cast<unsigned long long>(frames),
              inputs->size(), LayoutName(*layout).c_str(), Megabytes(bytes_in).c_str(),
              db_path.c_str(), Megabytes(stats.file_bytes).c_str(),
              bytes_in == 0 ? 0.0 : static_cast<double>(stats.file_bytes) / bytes_in);
  if (!failures.empty()) {
    std::fprintf(stderr, "mocapdb import: %zu of %zu files failed\n", failures.size(), inputs->size());
    return 1;
  }
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(import, "import", "store BVH files in a database (parallel parse, batched commits)",
                RunImport);

}  // namespace mocapdb::cli
