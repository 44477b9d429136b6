// The engines the benchmarks compare, by the names used in benchmark names:
//   memcpy          the floor (memcpy_store.h)
//   mocapdb         mocapdb's Database
//   bdb-hash-4k     Berkeley DB hash, 4 KB pages (the paper's engine, defaults)
//   bdb-hash-64k    Berkeley DB hash, 64 KB pages (its best page size here)
//   bdb-btree-4k    Berkeley DB B-tree, 4 KB pages
//   bdb-btree-64k   Berkeley DB B-tree, 64 KB pages
//   tc-hash         Tokyo Cabinet hash
//   lmdb            LMDB
// Get benchmarks add the variant mocapdb-verify: the mocapdb store read with
// checksum verification on (mocapdb is read with it off).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "bench/baselines/motion_store.h"

namespace mocapdb::bench {

// What a store will hold, to size caches so that everything fits.
struct StoreSizing {
  uint64_t data_bytes = 0;  // pose bytes of every motion
  uint64_t records = 0;     // key-value entries
};

// Every store name above, in report order.
const std::vector<std::string>& StoreNames();

// Creates an empty store `name` with its files under `directory`. Caches are
// sized from `sizing` to hold everything; "bdb-...@<N>MiB" asks for a Berkeley
// DB cache of N MiB instead (to measure a database larger than its cache).
Result<std::unique_ptr<MotionStore>> CreateStore(std::string_view name,
                                                 const std::string& directory,
                                                 const StoreSizing& sizing);

// An engine as get benchmarks name it: a store, read with or without checksum
// verification (only mocapdb has checksums).
struct EngineVariant {
  std::string name;   // in benchmark names
  std::string store;  // one of StoreNames()
  bool verify = false;
};

// Every variant, in report order: memcpy, mocapdb, mocapdb-verify, then the baselines.
std::vector<EngineVariant> GetEngines();

}  // namespace mocapdb::bench
