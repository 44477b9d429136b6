// Helpers shared by the test binaries: where the shared data is, temporary
// directories, and running the `mocapdb` command.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace mocapdb::testing {

// ../shared/data (or $MOCAPDB_DATA) if it exists, else nullopt.
std::optional<std::filesystem::path> SharedDataDir();

// tests/data in the source tree (golden files).
std::filesystem::path TestDataDir();

// Every regular file under `dir` whose extension is `ext` (".bvh"), sorted.
std::vector<std::filesystem::path> FilesUnder(const std::filesystem::path& dir,
                                              const std::string& ext);

// Reads a whole file; fails the test if it cannot.
std::string ReadFileOrDie(const std::filesystem::path& path);
void WriteFileOrDie(const std::filesystem::path& path, const std::string& bytes);

// A fresh directory under the system temp dir, removed with its contents on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// The result of running the mocapdb command ($MOCAPDB_BIN) with `args`.
struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};
// Limits on one run of the command; 0 is none.
struct RunLimits {
  // Killed by SIGALRM after this long (exit_code 128 + SIGALRM): a test of
  // something that must not block fails instead of hanging.
  unsigned seconds = 0;
  // RLIMIT_AS: allocations beyond it fail (std::bad_alloc in the command).
  uint64_t address_space_bytes = 0;
};
CommandResult RunMocapdb(const std::vector<std::string>& args, const RunLimits& limits = {});

}  // namespace mocapdb::testing

// Skips the current test with a clear message when ../shared/data is absent;
// otherwise declares `data_dir` (std::filesystem::path).
#define MOCAPDB_REQUIRE_SHARED_DATA(data_dir)                                              \
  auto data_dir##_optional = ::mocapdb::testing::SharedDataDir();                          \
  if (!data_dir##_optional) {                                                              \
    GTEST_SKIP() << "../shared/data is absent (set MOCAPDB_DATA to point at it); skipped"; \
  }                                                                                        \
  const std::filesystem::path data_dir = *data_dir##_optional
