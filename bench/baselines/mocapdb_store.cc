#include "bench/baselines/mocapdb_store.h"

#include <filesystem>

namespace mocapdb::bench {

Result<std::unique_ptr<MocapdbStore>> MocapdbStore::Create(const std::string& path) {
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
  std::unique_ptr<MocapdbStore> store(new MocapdbStore(path));
  OpenOptions options;
  options.read_only = false;
  options.create_if_missing = true;
  MOCAPDB_ASSIGN_OR_RETURN(store->database_, Database::Open(path, options));
  return store;
}

Status MocapdbStore::Put(std::string_view key, const Motion& motion, const Layout& layout) {
  return database_->Put(key, motion, layout, /*replace=*/true);
}

Status MocapdbStore::Reopen() {
  database_.reset();
  MOCAPDB_ASSIGN_OR_RETURN(database_, Database::Open(path_));
  return Status::Ok();
}

Status MocapdbStore::Get(std::string_view key, const GetRequest& request, const PoseBuffer& out) {
  MOCAPDB_ASSIGN_OR_RETURN(MotionRef motion, database_->Find(key));
  return database_->Get(motion, request, out);
}

StoreSettings MocapdbStore::Settings() const {
  StoreSettings settings;
  settings.engine = "mocapdb";
  settings.notes = "one memory-mapped file; the OS page cache is its only cache";
  return settings;
}

}  // namespace mocapdb::bench
