#include "bench/baselines/tokyo_store.h"

#include <algorithm>
#include <filesystem>

namespace mocapdb::bench {
namespace {

// TC's own default for the extra mapped memory.
constexpr int64_t kDefaultXmsiz = 64ll << 20;

}  // namespace

Result<std::unique_ptr<TokyoStore>> TokyoStore::Create(const std::string& path,
                                                       const TokyoOptions& options) {
  std::unique_ptr<TokyoStore> store(new TokyoStore(path, options));
  MOCAPDB_RETURN_IF_ERROR(store->Open(/*create=*/true));
  return store;
}

TokyoStore::~TokyoStore() { Close(); }

Status TokyoStore::Error(std::string_view what) const {
  return Status::IOError(path() + ": Tokyo Cabinet " + std::string(what) + ": " +
                         tchdberrmsg(tchdbecode(hdb_)));
}

Status TokyoStore::Open(bool create) {
  hdb_ = tchdbnew();
  if (create) {
    int64_t buckets = options_.expected_records > 0 ? int64_t(options_.expected_records) * 2 : -1;
    if (!tchdbtune(hdb_, buckets, -1, -1, HDBTLARGE)) return Error("tune");
  }
  std::error_code error;
  uintmax_t file_bytes = create ? 0 : std::filesystem::file_size(path(), error);
  xmsiz_ = std::max<int64_t>(kDefaultXmsiz, error ? 0 : int64_t(file_bytes));
  if (!tchdbsetxmsiz(hdb_, xmsiz_)) return Error("setxmsiz");
  int mode = create ? (HDBOWRITER | HDBOCREAT | HDBOTRUNC) : HDBOREADER;
  if (!tchdbopen(hdb_, path().c_str(), mode)) return Error("open");
  return Status::Ok();
}

void TokyoStore::Close() {
  if (hdb_ == nullptr) return;
  tchdbclose(hdb_);
  tchdbdel(hdb_);
  hdb_ = nullptr;
}

Status TokyoStore::Put(std::string_view key, std::span<const std::byte> value) {
  if (!tchdbput(hdb_, key.data(), int(key.size()), value.data(), int(value.size()))) {
    return Error("put");
  }
  return Status::Ok();
}

Status TokyoStore::Sync() {
  if (!tchdbsync(hdb_)) return Error("sync");
  return Status::Ok();
}

Status TokyoStore::Reopen() {
  Close();
  return Open(/*create=*/false);
}

Result<size_t> TokyoStore::GetInto(std::string_view key, std::span<std::byte> out) {
  if (out.empty()) {
    int size = tchdbvsiz(hdb_, key.data(), int(key.size()));
    if (size >= 0) return size_t(size);
    if (tchdbecode(hdb_) == TCENOREC) return MissingKey(key);
    return Error("vsiz");
  }
  int got = tchdbget3(hdb_, key.data(), int(key.size()), out.data(), int(out.size()));
  if (got < 0) {
    if (tchdbecode(hdb_) == TCENOREC) return MissingKey(key);
    return Error("get");
  }
  if (size_t(got) < out.size()) return size_t(got);
  int size = tchdbvsiz(hdb_, key.data(), int(key.size()));
  if (size < 0) return Error("vsiz");
  return size_t(size);
}

Result<std::span<const std::byte>> TokyoStore::Fetch(std::string_view key,
                                                     std::vector<std::byte>* scratch) {
  MOCAPDB_ASSIGN_OR_RETURN(size_t size, GetInto(key, *scratch));
  if (size >= scratch->size()) {
    scratch->resize(size + 1);
    MOCAPDB_ASSIGN_OR_RETURN(size, GetInto(key, *scratch));
  }
  return std::span<const std::byte>(scratch->data(), size);
}

StoreSettings TokyoStore::Settings() const {
  StoreSettings settings;
  settings.engine = std::string("Tokyo Cabinet ") + tcversion + " hash";
  settings.cache_bytes = uint64_t(xmsiz_);
  settings.notes = "xmsiz (mapped region) raised to the file size; record cache off (TC default)";
  return settings;
}

}  // namespace mocapdb::bench
