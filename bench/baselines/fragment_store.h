// FragmentStore: the one key-value interface behind which every baseline
// engine (Berkeley DB, Tokyo Cabinet, LMDB) stores the paper's fragments.
//
// A store is a single-process, single-threaded handle on its files. Puts are
// visible to later gets at once; Sync() makes them durable (and the files'
// pages clean, so a cold run can drop them from the page cache). Reopen()
// closes and reopens the files, emptying the engine's own cache.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/status.h"

namespace mocapdb::bench {

// How a store was configured, for the report (effective sizes, as the engine
// itself reports them after open).
struct StoreSettings {
  std::string engine;        // "Berkeley DB 5.3 hash", ...
  uint32_t page_bytes = 0;   // 0 when the engine has no page size to choose
  uint64_t cache_bytes = 0;  // the engine's own cache (BDB mpool, TC xmsiz, LMDB map)
  std::string notes;
};

class FragmentStore {
 public:
  virtual ~FragmentStore() = default;

  // Stores `value` under `key`, replacing any previous value.
  virtual Status Put(std::string_view key, std::span<const std::byte> value) = 0;
  // Makes every Put durable and flushes the files.
  virtual Status Sync() = 0;
  // Closes and reopens the files read-only; the engine's cache starts empty.
  virtual Status Reopen() = 0;

  // Copies the value under `key` into `out` when it fits and returns its size.
  // A value larger than out.size() is not copied; its size is returned so the
  // caller can grow the buffer and ask again. NotFound for a missing key.
  virtual Result<size_t> GetInto(std::string_view key, std::span<std::byte> out) = 0;

  // The value under `key` as a span valid until the next call on this store:
  // into *scratch (grown as needed) by default; an engine that lends its own
  // memory (LMDB's map) returns a span into it instead, skipping a copy.
  virtual Result<std::span<const std::byte>> Fetch(std::string_view key,
                                                   std::vector<std::byte>* scratch);

  // The files holding the data (for page-cache drops and sizes).
  virtual std::vector<std::string> Files() const = 0;
  virtual StoreSettings Settings() const = 0;
};

// Sum of the sizes of `files` on disk.
uint64_t FileBytes(const std::vector<std::string>& files);

}  // namespace mocapdb::bench
