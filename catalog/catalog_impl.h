// Internal: what a Catalog holds, shared by its source files.
#pragma once

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "mocapdb/catalog.h"

namespace mocapdb {

// Looks keys up by string_view: routing a candidate allocates nothing.
struct KeyHash {
  using is_transparent = void;
  size_t operator()(std::string_view key) const { return std::hash<std::string_view>{}(key); }
};

struct Catalog::Impl {
  std::string path;
  bool is_catalog_file = false;
  std::vector<CatalogEntry> entries;
  std::vector<std::shared_ptr<const Database>> shards;
  // Key -> shard; empty for a catalog of one, where every key is shard 0's.
  std::unordered_map<std::string, size_t, KeyHash, std::equal_to<>> shard_of_key;

  // The merged phase index, built on first use (catalog_phase_index.cc).
  mutable std::once_flag phase_index_once;
  mutable std::vector<std::byte> phase_index_bytes;
  mutable std::optional<Result<PhaseIndex>> phase_index;

  // "CATALOG:LINE: LOCATION" for messages about shard s.
  std::string ShardName(size_t s) const;
  Result<PhaseIndex> MergePhaseIndexes() const;
};

}  // namespace mocapdb
