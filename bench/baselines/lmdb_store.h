// LmdbStore: LMDB (memory-mapped B+tree) as a FragmentStore.
//
// LMDB hands back a pointer into its map: Fetch returns that span (valid until
// the next call), and the decoder copies the bytes it needs from it, so the
// data is touched, not only located. Reads share one read-only transaction
// that is renewed after every write, as a long-lived reader would keep one.
// Puts go into one write transaction committed every 128 MiB and at Sync()
// (MDB_NOSYNC while loading; Sync() flushes with mdb_env_sync).
#pragma once

#include <memory>
#include <string>

#include "bench/baselines/single_file_store.h"

struct MDB_env;
struct MDB_txn;

namespace mocapdb::bench {

struct LmdbOptions {
  // LMDB's default map is 10 MB; the map is sparse, so a generous size is free.
  uint64_t map_bytes = 64ull << 30;
};

class LmdbStore : public SingleFileStore {
 public:
  // Creates (truncating) the database file at `path` (and `path`-lock).
  static Result<std::unique_ptr<LmdbStore>> Create(const std::string& path,
                                                   const LmdbOptions& options);
  ~LmdbStore() override;

  Status Put(std::string_view key, std::span<const std::byte> value) override;
  Status Sync() override;
  Status Reopen() override;
  Result<size_t> GetInto(std::string_view key, std::span<std::byte> out) override;
  Result<std::span<const std::byte>> Fetch(std::string_view key,
                                           std::vector<std::byte>* scratch) override;
  StoreSettings Settings() const override;

 private:
  LmdbStore(std::string path, const LmdbOptions& options)
      : SingleFileStore(std::move(path)), options_(options) {}
  Status Open();
  void Close();
  Status CommitWrites();
  Result<std::span<const std::byte>> Lookup(std::string_view key);

  LmdbOptions options_;
  MDB_env* env_ = nullptr;
  unsigned int dbi_ = 0;
  MDB_txn* write_txn_ = nullptr;
  MDB_txn* read_txn_ = nullptr;  // reset (not freed) while writes are pending
  bool read_txn_live_ = false;
  uint64_t pending_bytes_ = 0;
};

}  // namespace mocapdb::bench
