#include "tests/test_support.h"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

namespace mocapdb::testing {

std::optional<std::filesystem::path> SharedDataDir() {
  std::filesystem::path dir = MOCAPDB_SHARED_DATA;
  if (const char* env = std::getenv("MOCAPDB_DATA")) dir = env;
  std::error_code ec;
  if (std::filesystem::is_directory(dir, ec)) return dir;
  return std::nullopt;
}

std::filesystem::path TestDataDir() { return MOCAPDB_TEST_DATA; }

std::vector<std::filesystem::path> FilesUnder(const std::filesystem::path& dir,
                                              const std::string& ext) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ext) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string ReadFileOrDie(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void WriteFileOrDie(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  EXPECT_TRUE(out.good()) << "cannot write " << path;
}

TempDir::TempDir() {
  std::random_device random;
  std::filesystem::path base = std::filesystem::temp_directory_path();
  for (;;) {
    path_ = base / ("mocapdb-test-" + std::to_string(random()));
    std::error_code ec;
    if (std::filesystem::create_directory(path_, ec)) break;
  }
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

namespace {

std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace

CommandResult RunMocapdb(const std::vector<std::string>& args, const RunLimits& limits) {
  CommandResult result;
  const char* bin = std::getenv("MOCAPDB_BIN");
  EXPECT_NE(bin, nullptr) << "MOCAPDB_BIN is not set (run the tests through ctest)";
  if (bin == nullptr) return result;
  TempDir capture;
  std::filesystem::path out_path = capture / "out";
  std::filesystem::path err_path = capture / "err";
  pid_t pid = fork();
  if (pid == 0) {
    FILE* out = std::freopen(out_path.c_str(), "w", stdout);
    FILE* err = std::freopen(err_path.c_str(), "w", stderr);
    if (out == nullptr || err == nullptr) _exit(127);
    if (limits.address_space_bytes > 0) {
      const rlimit bytes{limits.address_space_bytes, limits.address_space_bytes};
      if (setrlimit(RLIMIT_AS, &bytes) != 0) _exit(127);
    }
    if (limits.seconds > 0) alarm(limits.seconds);  // both survive execv
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(bin));
    for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
    argv.push_back(nullptr);
    execv(bin, argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = Slurp(out_path);
  result.err = Slurp(err_path);
  return result;
}

}  // namespace mocapdb::testing
