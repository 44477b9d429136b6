#include "bench/baselines/engines.h"

#include <charconv>

#include "bench/baselines/berkeley_store.h"
#include "bench/baselines/fragment_motion_store.h"
#include "bench/baselines/lmdb_store.h"
#include "bench/baselines/memcpy_store.h"
#include "bench/baselines/mocapdb_store.h"
#include "bench/baselines/tokyo_store.h"

namespace mocapdb::bench {
namespace {

// Room for BDB's page overhead (hash buckets, partly filled overflow pages,
// B-tree internal pages) so the whole database stays in its cache.
uint64_t BerkeleyCacheBytes(const StoreSizing& sizing) {
  return 2 * sizing.data_bytes + sizing.records * 256 + (64ull << 20);
}

Result<std::unique_ptr<MotionStore>> Wrap(Result<std::unique_ptr<FragmentStore>> store) {
  if (!store.ok()) return store.status();
  return std::unique_ptr<MotionStore>(new FragmentMotionStore(std::move(store).value()));
}

template <typename T>
Result<std::unique_ptr<FragmentStore>> Upcast(Result<std::unique_ptr<T>> store) {
  if (!store.ok()) return store.status();
  return std::unique_ptr<FragmentStore>(std::move(store).value());
}

}  // namespace

const std::vector<std::string>& StoreNames() {
  static const std::vector<std::string> names = {"memcpy",       "mocapdb",      "bdb-hash-4k",
                                                 "bdb-hash-64k", "bdb-btree-4k", "bdb-btree-64k",
                                                 "tc-hash",      "lmdb"};
  return names;
}

Result<std::unique_ptr<MotionStore>> CreateStore(std::string_view name,
                                                 const std::string& directory,
                                                 const StoreSizing& sizing) {
  std::string base = directory + "/" + std::string(name.substr(0, name.find('@')));
  uint64_t cache_override = 0;
  if (size_t at = name.find('@'); at != std::string_view::npos) {
    std::string_view size = name.substr(at + 1);
    auto [end, ec] = std::from_chars(size.data(), size.data() + size.size(), cache_override);
    std::string_view unit(end, size.data() + size.size() - end);
    if (ec != std::errc() || unit != "MiB" || !name.starts_with("bdb-")) {
      return Status::InvalidArgument("engine '" + std::string(name) +
                                     "': only bdb-* take a cache size, as in @16MiB");
    }
    cache_override <<= 20;
    name = name.substr(0, at);
  }
  if (name == "memcpy") return std::unique_ptr<MotionStore>(new MemcpyStore());
  if (name == "mocapdb") {
    MOCAPDB_ASSIGN_OR_RETURN(std::unique_ptr<MocapdbStore> store,
                             MocapdbStore::Create(base + ".mocapdb"));
    return std::unique_ptr<MotionStore>(std::move(store));
  }
  if (name.starts_with("bdb-")) {
    BerkeleyOptions options;
    options.method = name.starts_with("bdb-hash") ? BerkeleyOptions::Method::kHash
                                                  : BerkeleyOptions::Method::kBtree;
    options.page_bytes = name.ends_with("-64k") ? 65536 : 4096;
    options.cache_bytes = cache_override ? cache_override : BerkeleyCacheBytes(sizing);
    return Wrap(Upcast(BerkeleyStore::Create(base + ".db", options)));
  }
  if (name == "tc-hash") {
    TokyoOptions options;
    options.expected_records = sizing.records;
    return Wrap(Upcast(TokyoStore::Create(base + ".tch", options)));
  }
  if (name == "lmdb") return Wrap(Upcast(LmdbStore::Create(base + ".mdb", LmdbOptions{})));
  return Status::InvalidArgument("unknown engine '" + std::string(name) + "'");
}

std::vector<EngineVariant> GetEngines() {
  std::vector<EngineVariant> engines;
  for (const std::string& store : StoreNames()) {
    engines.push_back({store, store, false});
    if (store == "mocapdb") engines.push_back({"mocapdb-verify", store, true});
  }
  return engines;
}

}  // namespace mocapdb::bench
