// Splitting one database into N databases and the catalog that lists them
// (spec/catalog.md section 6): what `mocapdb shard` runs.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/status.h"

namespace mocapdb {

enum class ShardBy : uint8_t {
  kHash,       // FNV-1a-64 of the key's bytes, modulo the shard count
  kKeyPrefix,  // whole prefixes (up to the first '_') in contiguous runs of keys
};

struct ShardOptions {
  static constexpr uint32_t kMaxShards = 1024;
  uint32_t count = 2;  // 1 to kMaxShards
  ShardBy by = ShardBy::kHash;
};

// Parses "hash" or "key-prefix".
Result<ShardBy> ParseShardBy(std::string_view text);

// FNV-1a, 64 bits (offset basis 0xcbf29ce484222325, prime 0x100000001b3): the
// documented, stable hash of kHash.
uint64_t ShardKeyHash(std::string_view key);

// The shard of each of `sorted_keys` (bytewise sorted, distinct) under `options`.
std::vector<uint32_t> AssignShards(const std::vector<std::string>& sorted_keys,
                                   const ShardOptions& options);

// The file names `WriteShards` uses inside its folder.
std::string ShardFileName(uint32_t shard);
inline constexpr std::string_view kShardCatalogFileName = "catalog.mocapdb-catalog";

// Writes every motion of `source` (layout, warnings, feature section), its
// feature schema and its phase index split by key into OUTDIR/shard-NNN.mocapdb,
// then OUTDIR/catalog.mocapdb-catalog; returns the catalog's path. Refuses
// (InvalidArgument) an output file that exists, and a source with a damaged
// entry (its Corruption), before writing anything.
Result<std::string> WriteShards(const Database& source, const ShardOptions& options,
                                const std::string& outdir);

}  // namespace mocapdb
