#include "cli/progress.h"

#include <unistd.h>

#include <cstdio>

namespace mocapdb::cli {

std::string Megabytes(uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f MB", static_cast<double>(bytes) / 1e6);
  return text;
}

ProgressBar::ProgressBar(uint64_t total_files, uint64_t total_bytes)
    : enabled_(::isatty(STDERR_FILENO) == 1),
      total_files_(total_files),
      total_bytes_(total_bytes),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() { Clear(); }

void ProgressBar::Update(uint64_t files, uint64_t bytes) {
  if (!enabled_) return;
  auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - last_draw_ < std::chrono::milliseconds(100) && files < total_files_) return;
  last_draw_ = now;
  Draw(files, bytes);
}

void ProgressBar::Draw(uint64_t files, uint64_t bytes) {
  constexpr int kWidth = 24;
  double fraction = total_bytes_ == 0 ? 1.0 : static_cast<double>(bytes) / total_bytes_;
  if (fraction > 1.0) fraction = 1.0;
  int filled = static_cast<int>(fraction * kWidth);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  double rate = seconds > 0 ? static_cast<double>(bytes) / 1e6 / seconds : 0.0;
  double eta = rate > 0
                   ? static_cast<double>(total_bytes_ - std::min(bytes, total_bytes_)) / 1e6 / rate
                   : 0.0;
  std::string bar(filled, '#');
  bar.append(kWidth - filled, '.');
  std::fprintf(stderr, "\r[%s] %llu/%llu files, %s/%s, %.1f MB/s, ETA %.0fs   ", bar.c_str(),
               static_cast<unsigned long long>(files),
               static_cast<unsigned long long>(total_files_), Megabytes(bytes).c_str(),
               Megabytes(total_bytes_).c_str(), rate, eta);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::Clear() {
  if (!enabled_ || !drawn_) return;
  std::fprintf(stderr, "\r%*s\r", 100, "");
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace mocapdb::cli
