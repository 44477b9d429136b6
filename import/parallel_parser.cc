#include "import/parallel_parser.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>

namespace mocapdb::internal {
namespace {

// A BVH text beyond this is refused before anything is allocated for it
// (spec/limits.md section 1): the frame count is 32 bits, and no real file
// comes near it.
constexpr uint64_t kMaxBvhBytes = uint64_t{4} << 30;

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Result<std::string> ReadWholeFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return Status::IOError(path + ": " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat info;
  if (::fstat(fd, &info) != 0) return Status::IOError(path + ": " + std::strerror(errno));
  if (!S_ISREG(info.st_mode)) return Status::InvalidArgument(path + ": not a regular file");
  if (static_cast<uint64_t>(info.st_size) > kMaxBvhBytes) {
    return Status::InvalidArgument(path + ": " + std::to_string(info.st_size) +
                                   " bytes, above the BVH limit of 4 GiB");
  }
  std::string text(static_cast<size_t>(info.st_size), '\0');
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::read(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return Status::IOError(path + ": " + std::strerror(errno));
    if (n == 0) break;  // the file shrank while we read: parse what is there
    done += static_cast<size_t>(n);
  }
  text.resize(done);
  return text;
}

}  // namespace

Result<BvhDocument> ReadAndParseBvh(const InputFile& input, ParseTimes* times) {
  const std::string path = input.path.string();
  auto start = std::chrono::steady_clock::now();
  Result<std::string> text = ReadWholeFile(path);
  times->read_seconds += SecondsSince(start);
  if (!text.ok()) return text.status();
  start = std::chrono::steady_clock::now();
  BvhReadOptions options;
  options.source_name = path;
  Result<BvhDocument> parsed = ReadBvh(*text, options);
  times->parse_seconds += SecondsSince(start);
  return parsed;
}

Result<std::vector<FileMotion>> ReadMotionFile(const InputFile& input,
                                               const std::vector<ImportFormat>& formats,
                                               ParseTimes* times) {
  std::string extension = input.path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const ImportFormat& format : formats) {
    if (format.extension != extension) continue;
    const auto start = std::chrono::steady_clock::now();
    Result<std::vector<FileMotion>> motions = format.read(input.path.string());
    times->parse_seconds += SecondsSince(start);
    return motions;
  }
  MOCAPDB_ASSIGN_OR_RETURN(BvhDocument parsed, ReadAndParseBvh(input, times));
  std::vector<FileMotion> motions(1);
  motions[0].motion = std::move(parsed.motion);
  motions[0].warnings = std::move(parsed.warnings);
  return motions;
}

ParallelParser::ParallelParser(const std::vector<InputFile>& inputs, unsigned jobs,
                               std::vector<ImportFormat> formats)
    : inputs_(inputs),
      formats_(std::move(formats)),
      results_(inputs.size()),
      window_(2 * size_t{jobs} + 2) {
  for (unsigned i = 0; i < jobs; ++i) threads_.emplace_back([this] { Work(); });
}

ParallelParser::~ParallelParser() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  ready_.notify_all();
  for (std::thread& thread : threads_) thread.join();
}

Result<std::vector<FileMotion>> ParallelParser::Take(size_t i) {
  std::unique_lock<std::mutex> lock(mutex_);
  ready_.wait(lock, [&] { return results_[i].has_value(); });
  Result<std::vector<FileMotion>> result = std::move(*results_[i]);
  results_[i].reset();
  consumed_ = i + 1;
  ready_.notify_all();
  return result;
}

ParseTimes ParallelParser::times() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return times_;
}

void ParallelParser::Work() {
  for (;;) {
    size_t i;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      ready_.wait(lock,
                  [&] { return stop_ || (next_ < inputs_.size() && next_ < consumed_ + window_); });
      if (stop_ || next_ >= inputs_.size()) return;
      i = next_++;
    }
    ParseTimes spent;
    Result<std::vector<FileMotion>> parsed = ReadMotionFile(inputs_[i], formats_, &spent);
    std::lock_guard<std::mutex> lock(mutex_);
    times_.read_seconds += spent.read_seconds;
    times_.parse_seconds += spent.parse_seconds;
    results_[i] = std::move(parsed);
    ready_.notify_all();
  }
}

}  // namespace mocapdb::internal
