// A one-line progress bar for long commands (mocapdb import): files, MB,
// rate and ETA, redrawn at most ten times a second on stderr, and only when
// stderr is a terminal (isatty), so logs and pipes get no control characters.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace mocapdb::cli {

class ProgressBar {
 public:
  ProgressBar(uint64_t total_files, uint64_t total_bytes);
  ~ProgressBar();

  bool enabled() const { return enabled_; }
  // Reports that `files` files holding `bytes` bytes are done in all.
  void Update(uint64_t files, uint64_t bytes);
  // Clears the bar (before printing other output, and at the end).
  void Clear();

 private:
  void Draw(uint64_t files, uint64_t bytes);
  bool enabled_;
  uint64_t total_files_;
  uint64_t total_bytes_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  bool drawn_ = false;
};

// "12.3 MB" style.
std::string Megabytes(uint64_t bytes);

}  // namespace mocapdb::cli
