// MocapdbStore: mocapdb's own Database behind the benchmarks' MotionStore
// interface. Get is Database::Find followed by Database::Get into the caller's
// PoseBuffer; request.verify_checksums is passed through.
#pragma once

#include <memory>
#include <string>

#include "bench/baselines/motion_store.h"
#include "mocapdb/database.h"

namespace mocapdb::bench {

class MocapdbStore : public MotionStore {
 public:
  // Creates (truncating) a database at `path`, open for writing.
  static Result<std::unique_ptr<MocapdbStore>> Create(const std::string& path);

  Status Put(std::string_view key, const Motion& motion, const Layout& layout) override;
  Status Commit() override { return database_->Commit(); }
  // Closes the writer (or reader) and opens the file read-only.
  Status Reopen() override;
  Status Get(std::string_view key, const GetRequest& request, const PoseBuffer& out) override;
  std::vector<std::string> Files() const override { return {path_}; }
  StoreSettings Settings() const override;

  // For the view benchmarks, which need the Database itself.
  const Database& database() const { return *database_; }

 private:
  explicit MocapdbStore(std::string path) : path_(std::move(path)) {}

  std::string path_;
  std::unique_ptr<Database> database_;
};

}  // namespace mocapdb::bench
