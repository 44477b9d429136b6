#include "bench/baselines/scratch_database.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace mocapdb::bench {
namespace {

[[noreturn]] void Abort(const std::string& what, const Status& status) {
  std::fprintf(stderr, "benchmark setup: %s: %s\n", what.c_str(), status.ToString().c_str());
  std::exit(1);
}

}  // namespace

Layout BenchLayout(const std::string& name) {
  const size_t plus = name.find('+');
  auto layout = ParseAccessMode(name.substr(0, plus));
  if (!layout.ok()) Abort("layout '" + name + "'", layout.status());
  if (plus != std::string::npos) {
    if (Status status = ParseCompression(name.substr(plus + 1), &*layout); !status.ok()) {
      Abort("layout '" + name + "'", status);
    }
  }
  return *layout;
}

ScratchDatabase::ScratchDatabase(const std::string& name,
                                 const std::function<Status(Database& writer)>& fill) {
  dir_ =
      std::filesystem::temp_directory_path() / ("mocapdb-" + name + "-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir_);
  const std::string path = (dir_ / (name + ".mocap")).string();
  {
    auto writer = Database::Open(path, {.read_only = false, .create_if_missing = true});
    if (!writer.ok()) Abort(path, writer.status());
    if (Status status = fill(**writer); !status.ok()) Abort(path, status);
    if (Status status = (*writer)->Commit(); !status.ok()) Abort(path, status);
  }
  auto reader = Database::Open(path);
  if (!reader.ok()) Abort(path, reader.status());
  db_ = std::move(*reader);
}

ScratchDatabase::~ScratchDatabase() {
  db_.reset();
  std::error_code error;
  std::filesystem::remove_all(dir_, error);
}

}  // namespace mocapdb::bench
