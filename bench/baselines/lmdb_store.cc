#include "bench/baselines/lmdb_store.h"

#include <lmdb.h>

#include <cstring>
#include <filesystem>

namespace mocapdb::bench {
namespace {

constexpr uint64_t kCommitEveryBytes = 128ull << 20;

Status LmdbError(int code, const std::string& path, std::string_view what) {
  return Status::IOError(path + ": LMDB " + std::string(what) + ": " + mdb_strerror(code));
}

MDB_val KeyVal(std::string_view key) { return MDB_val{key.size(), const_cast<char*>(key.data())}; }

}  // namespace

Result<std::unique_ptr<LmdbStore>> LmdbStore::Create(const std::string& path,
                                                     const LmdbOptions& options) {
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
  std::filesystem::remove(path + "-lock", ignored);
  std::unique_ptr<LmdbStore> store(new LmdbStore(path, options));
  MOCAPDB_RETURN_IF_ERROR(store->Open());
  return store;
}

LmdbStore::~LmdbStore() { Close(); }

Status LmdbStore::Open() {
  int code = mdb_env_create(&env_);
  if (code != 0) return LmdbError(code, path(), "env_create");
  code = mdb_env_set_mapsize(env_, options_.map_bytes);
  if (code != 0) return LmdbError(code, path(), "set_mapsize");
  code = mdb_env_open(env_, path().c_str(), MDB_NOSUBDIR | MDB_NOSYNC, 0644);
  if (code != 0) return LmdbError(code, path(), "env_open");
  MDB_txn* txn = nullptr;
  code = mdb_txn_begin(env_, nullptr, 0, &txn);
  if (code != 0) return LmdbError(code, path(), "txn_begin");
  code = mdb_dbi_open(txn, nullptr, 0, &dbi_);
  if (code != 0) {
    mdb_txn_abort(txn);
    return LmdbError(code, path(), "dbi_open");
  }
  code = mdb_txn_commit(txn);
  if (code != 0) return LmdbError(code, path(), "txn_commit");
  return Status::Ok();
}

void LmdbStore::Close() {
  if (env_ == nullptr) return;
  if (write_txn_ != nullptr) mdb_txn_abort(write_txn_);
  if (read_txn_ != nullptr) mdb_txn_abort(read_txn_);
  write_txn_ = nullptr;
  read_txn_ = nullptr;
  read_txn_live_ = false;
  mdb_env_close(env_);
  env_ = nullptr;
}

Status LmdbStore::Put(std::string_view key, std::span<const std::byte> value) {
  if (read_txn_live_) {
    mdb_txn_reset(read_txn_);
    read_txn_live_ = false;
  }
  if (write_txn_ == nullptr) {
    int code = mdb_txn_begin(env_, nullptr, 0, &write_txn_);
    if (code != 0) return LmdbError(code, path(), "txn_begin");
  }
  MDB_val key_val = KeyVal(key);
  MDB_val value_val{value.size(), const_cast<std::byte*>(value.data())};
  int code = mdb_put(write_txn_, dbi_, &key_val, &value_val, 0);
  if (code != 0) return LmdbError(code, path(), "put");
  pending_bytes_ += value.size();
  if (pending_bytes_ >= kCommitEveryBytes) return CommitWrites();
  return Status::Ok();
}

Status LmdbStore::CommitWrites() {
  pending_bytes_ = 0;
  if (write_txn_ == nullptr) return Status::Ok();
  int code = mdb_txn_commit(write_txn_);
  write_txn_ = nullptr;
  if (code != 0) return LmdbError(code, path(), "txn_commit");
  return Status::Ok();
}

Status LmdbStore::Sync() {
  MOCAPDB_RETURN_IF_ERROR(CommitWrites());
  int code = mdb_env_sync(env_, 1);
  if (code != 0) return LmdbError(code, path(), "env_sync");
  return Status::Ok();
}

Status LmdbStore::Reopen() {
  MOCAPDB_RETURN_IF_ERROR(CommitWrites());
  Close();
  return Open();
}

Result<std::span<const std::byte>> LmdbStore::Lookup(std::string_view key) {
  if (write_txn_ != nullptr) MOCAPDB_RETURN_IF_ERROR(CommitWrites());
  if (!read_txn_live_) {
    int code = read_txn_ == nullptr ? mdb_txn_begin(env_, nullptr, MDB_RDONLY, &read_txn_)
                                    : mdb_txn_renew(read_txn_);
    if (code != 0) return LmdbError(code, path(), "read txn");
    read_txn_live_ = true;
  }
  MDB_val key_val = KeyVal(key);
  MDB_val value_val{0, nullptr};
  int code = mdb_get(read_txn_, dbi_, &key_val, &value_val);
  if (code == MDB_NOTFOUND) return MissingKey(key);
  if (code != 0) return LmdbError(code, path(), "get");
  return std::span<const std::byte>(static_cast<const std::byte*>(value_val.mv_data),
                                    value_val.mv_size);
}

Result<size_t> LmdbStore::GetInto(std::string_view key, std::span<std::byte> out) {
  MOCAPDB_ASSIGN_OR_RETURN(std::span<const std::byte> value, Lookup(key));
  if (value.size() <= out.size()) std::memcpy(out.data(), value.data(), value.size());
  return value.size();
}

Result<std::span<const std::byte>> LmdbStore::Fetch(std::string_view key, std::vector<std::byte>*) {
  return Lookup(key);
}

StoreSettings LmdbStore::Settings() const {
  StoreSettings settings;
  settings.engine = std::string("LMDB ") + MDB_VERSION_STRING;
  MDB_stat stat{};
  if (mdb_env_stat(env_, &stat) == 0) settings.page_bytes = stat.ms_psize;
  settings.cache_bytes = options_.map_bytes;
  settings.notes = "map size (sparse); the OS page cache is LMDB's only cache";
  return settings;
}

}  // namespace mocapdb::bench
