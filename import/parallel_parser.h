// Reads and parses input files on a pool of threads, at most a window of files
// ahead of the consumer, handing the results out in input order: BVH by the BVH
// reader, other extensions by the reader ImportOptions::formats gives for them.
// Internal to import/ (the bulk importer's producer side).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "mocapdb/bulk_importer.h"
#include "mocapdb/bvh_reader.h"
#include "mocapdb/input_files.h"

namespace mocapdb::internal {

// What the parser threads spent, summed over threads (CPU-side wall time of
// each call, so waiting for the disk counts as reading).
struct ParseTimes {
  double read_seconds = 0;   // open, fstat, read the whole file
  double parse_seconds = 0;  // ReadBvh: text to skeleton, quaternions, warnings;
                             // other formats: their whole reader (read included)
};

class ParallelParser {
 public:
  // REQUIRES: jobs >= 1; `inputs` outlives the parser.
  ParallelParser(const std::vector<InputFile>& inputs, unsigned jobs,
                 std::vector<ImportFormat> formats = {});
  ~ParallelParser();
  ParallelParser(const ParallelParser&) = delete;
  ParallelParser& operator=(const ParallelParser&) = delete;

  // The motions of input i. REQUIRES: i = 0, 1, 2, ... in turn.
  Result<std::vector<FileMotion>> Take(size_t i);
  // Totals so far (complete once every input has been taken).
  ParseTimes times() const;

 private:
  void Work();

  const std::vector<InputFile>& inputs_;
  const std::vector<ImportFormat> formats_;
  std::vector<std::optional<Result<std::vector<FileMotion>>>> results_;
  size_t window_;
  size_t next_ = 0;
  size_t consumed_ = 0;
  bool stop_ = false;
  ParseTimes times_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::vector<std::thread> threads_;
};

// Reads a regular file whole (refusing devices, FIFOs and files above
// 4 GiB), then parses it. Exposed for the benchmark of parse alone.
Result<BvhDocument> ReadAndParseBvh(const InputFile& input, ParseTimes* times);

// The motions of one input: through the format's reader for its extension, else
// ReadAndParseBvh.
Result<std::vector<FileMotion>> ReadMotionFile(const InputFile& input,
                                               const std::vector<ImportFormat>& formats,
                                               ParseTimes* times);

}  // namespace mocapdb::internal
