#include "bench/baselines/berkeley_store.h"

#include <db_cxx.h>

#include <filesystem>

namespace mocapdb::bench {
namespace {

Status BerkeleyError(int code, const std::string& path, std::string_view what) {
  return Status::IOError(path + ": Berkeley DB " + std::string(what) + ": " + db_strerror(code));
}

Dbt KeyDbt(std::string_view key) {
  Dbt dbt(const_cast<char*>(key.data()), static_cast<u_int32_t>(key.size()));
  return dbt;
}

}  // namespace

Result<std::unique_ptr<BerkeleyStore>> BerkeleyStore::Create(const std::string& path,
                                                             const BerkeleyOptions& options) {
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
  std::unique_ptr<BerkeleyStore> store(new BerkeleyStore(path, options));
  MOCAPDB_RETURN_IF_ERROR(store->Open(/*create=*/true));
  return store;
}

BerkeleyStore::BerkeleyStore(std::string path, const BerkeleyOptions& options)
    : SingleFileStore(std::move(path)), options_(options) {}

BerkeleyStore::~BerkeleyStore() { Close(); }

Status BerkeleyStore::Open(bool create) {
  db_ = std::make_unique<Db>(nullptr, DB_CXX_NO_EXCEPTIONS);
  uint64_t cache = options_.cache_bytes;
  int code = db_->set_cachesize(static_cast<u_int32_t>(cache >> 30),
                                static_cast<u_int32_t>(cache & ((1ull << 30) - 1)), 1);
  if (code != 0) return BerkeleyError(code, path(), "set_cachesize");
  if (create) {
    code = db_->set_pagesize(options_.page_bytes);
    if (code != 0) return BerkeleyError(code, path(), "set_pagesize");
  }
  DBTYPE type = options_.method == BerkeleyOptions::Method::kHash ? DB_HASH : DB_BTREE;
  u_int32_t flags = create ? DB_CREATE : DB_RDONLY;
  code = db_->open(nullptr, path().c_str(), nullptr, type, flags, 0644);
  if (code != 0) return BerkeleyError(code, path(), "open");
  return Status::Ok();
}

void BerkeleyStore::Close() {
  if (db_) db_->close(0);
  db_.reset();
}

Status BerkeleyStore::Put(std::string_view key, std::span<const std::byte> value) {
  Dbt key_dbt = KeyDbt(key);
  Dbt value_dbt(const_cast<std::byte*>(value.data()), static_cast<u_int32_t>(value.size()));
  int code = db_->put(nullptr, &key_dbt, &value_dbt, 0);
  if (code != 0) return BerkeleyError(code, path(), "put");
  return Status::Ok();
}

Status BerkeleyStore::Sync() {
  int code = db_->sync(0);
  if (code != 0) return BerkeleyError(code, path(), "sync");
  return Status::Ok();
}

Status BerkeleyStore::Reopen() {
  Close();
  return Open(/*create=*/false);
}

Result<size_t> BerkeleyStore::GetInto(std::string_view key, std::span<std::byte> out) {
  Dbt key_dbt = KeyDbt(key);
  Dbt value_dbt;
  value_dbt.set_data(out.data());
  value_dbt.set_ulen(static_cast<u_int32_t>(out.size()));
  value_dbt.set_flags(DB_DBT_USERMEM);
  int code = db_->get(nullptr, &key_dbt, &value_dbt, 0);
  if (code == 0 || code == DB_BUFFER_SMALL) return size_t{value_dbt.get_size()};
  if (code == DB_NOTFOUND) return MissingKey(key);
  return BerkeleyError(code, path(), "get");
}

StoreSettings BerkeleyStore::Settings() const {
  StoreSettings settings;
  bool hash = options_.method == BerkeleyOptions::Method::kHash;
  settings.engine = std::string("Berkeley DB ") + std::to_string(DB_VERSION_MAJOR) + "." +
                    std::to_string(DB_VERSION_MINOR) + (hash ? " hash" : " B-tree");
  u_int32_t page = 0;
  db_->get_pagesize(&page);
  settings.page_bytes = page;
  u_int32_t gbytes = 0, bytes = 0;
  int caches = 0;
  db_->get_cachesize(&gbytes, &bytes, &caches);
  settings.cache_bytes = (uint64_t{gbytes} << 30) + bytes;
  settings.notes = "private cache (no environment), requested " +
                   std::to_string(options_.cache_bytes >> 20) + " MiB";
  return settings;
}

}  // namespace mocapdb::bench
