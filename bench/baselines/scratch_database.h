// A mocapdb database that a benchmark builds once in a temporary directory
// and reads; removed with the directory when the program ends. And the layout
// names benchmarks use in their names ("frame:10+zstd").
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "mocapdb/database.h"
#include "mocapdb/layout.h"

namespace mocapdb::bench {

// "MODE" or "MODE+COMPRESSION" (e.g. "joint-frame:100+zstd") as a Layout.
// REQUIRES: a name the benchmark wrote (the program aborts on a typo).
Layout BenchLayout(const std::string& name);

class ScratchDatabase {
 public:
  // Creates `name`.mocap in a fresh directory, lets `fill` Put into it
  // (its first error ends the setup), commits and reopens it read-only. Aborts the program with the
  // reason on any failure: a benchmark without its data measures nothing.
  ScratchDatabase(const std::string& name, const std::function<Status(Database& writer)>& fill);
  ~ScratchDatabase();
  ScratchDatabase(const ScratchDatabase&) = delete;
  ScratchDatabase& operator=(const ScratchDatabase&) = delete;

  const Database& db() const { return *db_; }

 private:
  std::filesystem::path dir_;
  std::unique_ptr<Database> db_;
};

}  // namespace mocapdb::bench
