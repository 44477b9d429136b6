#include "mocapdb/bulk_importer.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include "import/parallel_parser.h"

namespace mocapdb {
namespace {

// The batch rule of spec/limits.md section 4: batches grow with the database
// so that the metadata every commit rewrites adds up to a few times its final
// size instead of growing with the square of the motion count, while a kill
// loses at most one batch and memory stays bounded.
constexpr uint64_t kBatchBytes = uint64_t{64} << 20;
constexpr uint64_t kMinBatchFiles = 256;
constexpr uint64_t kBatchFractionOfStored = 4;

class Stopwatch {
 public:
  explicit Stopwatch(double* total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~Stopwatch() {
    *total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  double* total_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

Result<ImportReport> ImportFiles(Database* db, const std::vector<InputFile>& inputs,
                                 const ImportOptions& options, const ImportCallback& on_file) {
  const auto start = std::chrono::steady_clock::now();
  ImportReport report;
  if (std::vector<std::string> collisions = KeyCollisions(inputs); !collisions.empty()) {
    std::string message =
        "two inputs have one key (nothing was imported; choose --key-from or"
        " --key-prefix, or import them apart):";
    for (const std::string& collision : collisions) message += "\n  " + collision;
    return Status::InvalidArgument(message);
  }
  const unsigned jobs =
      options.jobs != 0 ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  report.times.jobs = jobs;
  report.files = inputs.size();

  const uint64_t stored_before = db->Stats().motion_count;
  uint64_t done_bytes = 0, batch_bytes = 0, batch_files = 0;
  internal::ParallelParser parser(inputs, jobs, options.formats);
  for (size_t i = 0; i < inputs.size(); ++i) {
    const InputFile& input = inputs[i];
    ImportedFile outcome;
    outcome.input = &input;
    Result<std::vector<FileMotion>> parsed = [&] {
      Stopwatch wait(&report.times.wait);
      return parser.Take(i);
    }();
    done_bytes += input.bytes;
    if (!parsed.ok()) {
      outcome.status = parsed.status();
    } else {
      for (FileMotion& motion : *parsed) {
        outcome.warnings.insert(outcome.warnings.end(),
                                std::make_move_iterator(motion.warnings.begin()),
                                std::make_move_iterator(motion.warnings.end()));
        outcome.frames += motion.motion.frame_count;
      }
      report.warnings += outcome.warnings.size();
      report.warned_files += outcome.warnings.empty() ? 0 : 1;
      Stopwatch put(&report.times.put);
      // Every motion of the file is tried; the file's status is its first failure.
      for (FileMotion& motion : *parsed) {
        const std::string key = input.key + motion.key_suffix;
        Status stored =
            db->Put(key, motion.motion, options.layout, options.replace, outcome.warnings);
        if (stored.ok() && options.stage_with_motion) {
          MOCAPDB_RETURN_IF_ERROR(
              options.stage_with_motion(db, key, motion.motion, &outcome.warnings));
        }
        if (stored.ok()) {
          ++outcome.motions;
          report.frames += motion.motion.frame_count;
        } else if (outcome.status.ok()) {
          outcome.status = parsed->size() == 1 ? stored : stored.WithContext(key);
        }
      }
    }
    if (outcome.motions > 0) {
      report.motions += outcome.motions;
      report.bytes_in += input.bytes;
      batch_bytes += input.bytes;
      ++batch_files;
    }
    const uint64_t batch_limit =
        std::max(kMinBatchFiles, (stored_before + report.motions) / kBatchFractionOfStored);
    if (batch_bytes >= kBatchBytes || batch_files >= batch_limit) {
      Stopwatch commit(&report.times.commit);
      MOCAPDB_RETURN_IF_ERROR(db->Commit());
      ++report.times.commits;
      batch_bytes = 0;
      batch_files = 0;
    }
    if (on_file) on_file(outcome, i + 1, done_bytes);
    if (!outcome.status.ok()) report.failures.push_back(std::move(outcome));
  }
  {
    Stopwatch commit(&report.times.commit);
    MOCAPDB_RETURN_IF_ERROR(db->Commit());
    ++report.times.commits;
  }
  const internal::ParseTimes parse_times = parser.times();
  report.times.read = parse_times.read_seconds;
  report.times.parse = parse_times.parse_seconds;
  report.times.wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace mocapdb
