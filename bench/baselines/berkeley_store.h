// BerkeleyStore: Berkeley DB 5.3 (C++ API, no environment: a private cache in
// process memory) as a FragmentStore, with the hash access method the paper
// used or a B-tree, and a chosen page size.
//
// Values larger than a page live on chains of overflow pages (BDB's docs call
// that a significant penalty); 64 KB, the largest page size, shortens them.
// Gets use DB_DBT_USERMEM: BDB copies straight into the caller's buffer.
#pragma once

#include <memory>
#include <string>

#include "bench/baselines/single_file_store.h"

class Db;

namespace mocapdb::bench {

struct BerkeleyOptions {
  enum class Method { kHash, kBtree };
  Method method = Method::kHash;
  uint32_t page_bytes = 4096;  // BDB's usual default on this file system
  // The cache BDB is asked for; it raises sizes under 500 MB by 25%
  // internally: Settings() reports the effective size.
  uint64_t cache_bytes = 64ull << 20;
};

class BerkeleyStore : public SingleFileStore {
 public:
  // Creates (truncating) the database file at `path`.
  static Result<std::unique_ptr<BerkeleyStore>> Create(const std::string& path,
                                                       const BerkeleyOptions& options);
  ~BerkeleyStore() override;

  Status Put(std::string_view key, std::span<const std::byte> value) override;
  Status Sync() override;
  Status Reopen() override;
  Result<size_t> GetInto(std::string_view key, std::span<std::byte> out) override;
  StoreSettings Settings() const override;

 private:
  BerkeleyStore(std::string path, const BerkeleyOptions& options);
  Status Open(bool create);
  void Close();

  BerkeleyOptions options_;
  std::unique_ptr<Db> db_;
};

}  // namespace mocapdb::bench
