// Catalog: opening the shards, and routing each key to the one holding it.
#include <algorithm>
#include <mutex>

#include "catalog/catalog_file.h"
#include "catalog/catalog_impl.h"
#include "catalog/parallel_for.h"
#include "mocapdb/pose_index_store.h"

namespace mocapdb {

std::string Catalog::Impl::ShardName(size_t s) const {
  if (!is_catalog_file) return path;
  return entries[s].location + " (" + path + ":" + std::to_string(entries[s].line) + ")";
}

Catalog::Catalog(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Catalog::~Catalog() = default;

Result<std::unique_ptr<Catalog>> Catalog::Open(const std::string& path) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->is_catalog_file = true;
  MOCAPDB_ASSIGN_OR_RETURN(impl->entries, ReadCatalogFile(path));
  const size_t count = impl->entries.size();
  std::vector<Status> failures(count);
  std::vector<std::vector<std::string>> keys(count);
  impl->shards.resize(count);
  ParallelFor(count, [&](size_t s) {
    const CatalogEntry& entry = impl->entries[s];
    const std::string where = path + ":" + std::to_string(entry.line);
    if (IsCatalogFile(entry.resolved)) {
      failures[s] = Status::InvalidArgument(where + ": " + entry.location +
                                            " is a catalog; catalogs may not include catalogs");
      return;
    }
    Result<std::unique_ptr<Database>> db = Database::Open(entry.resolved);
    if (!db.ok()) {
      failures[s] = db.status().WithContext(where);
      return;
    }
    keys[s] = (*db)->Keys();
    impl->shards[s] = std::move(db).value();
  });
  for (const Status& failure : failures) MOCAPDB_RETURN_IF_ERROR(failure);
  for (size_t s = 0; s < count; ++s) {
    for (std::string& key : keys[s]) {
      const auto [found, inserted] = impl->shard_of_key.emplace(std::move(key), s);
      if (inserted) continue;
      const CatalogEntry& first = impl->entries[found->second];
      const CatalogEntry& second = impl->entries[s];
      return Status::InvalidArgument(path + ": key '" + found->first + "' is in both " +
                                     first.location + " (line " + std::to_string(first.line) +
                                     ") and " + second.location + " (line " +
                                     std::to_string(second.line) + ")");
    }
  }
  return std::unique_ptr<Catalog>(new Catalog(std::move(impl)));
}

std::unique_ptr<Catalog> Catalog::OfDatabase(std::unique_ptr<Database> db) {
  auto impl = std::make_unique<Impl>();
  impl->path = db->path();
  impl->entries.push_back({db->path(), db->path(), 0});
  impl->shards.push_back(std::move(db));
  return std::unique_ptr<Catalog>(new Catalog(std::move(impl)));
}

Result<std::unique_ptr<Catalog>> Catalog::OpenDatabaseOrCatalog(const std::string& path) {
  if (IsCatalogFile(path)) return Open(path);
  MOCAPDB_ASSIGN_OR_RETURN(std::unique_ptr<Database> db, Database::Open(path));
  return OfDatabase(std::move(db));
}

const std::string& Catalog::path() const { return impl_->path; }
bool Catalog::is_catalog_file() const { return impl_->is_catalog_file; }
size_t Catalog::shard_count() const { return impl_->shards.size(); }
const CatalogEntry& Catalog::entry(size_t shard) const { return impl_->entries[shard]; }
const Database& Catalog::shard(size_t shard) const { return *impl_->shards[shard]; }
std::shared_ptr<const Database> Catalog::shared_shard(size_t shard) const {
  return impl_->shards[shard];
}

Result<size_t> Catalog::ShardOf(std::string_view key) const {
  if (!impl_->is_catalog_file) return size_t{0};
  const auto found = impl_->shard_of_key.find(key);
  if (found != impl_->shard_of_key.end()) return found->second;
  // Keys() leaves damaged entries out: one of them may be this key's, and
  // damage is never reported as absence.
  for (size_t s = 0; s < impl_->shards.size(); ++s) {
    Result<MotionRef> probe = impl_->shards[s]->Find(key);
    if (!probe.ok() && !probe.status().IsNotFound()) {
      return probe.status().WithContext(impl_->path + ":" + std::to_string(impl_->entries[s].line));
    }
  }
  return Status::NotFound(impl_->path + ": no motion '" + std::string(key) + "'");
}

Result<MotionRef> Catalog::Find(std::string_view key) const {
  MOCAPDB_ASSIGN_OR_RETURN(const size_t s, ShardOf(key));
  return impl_->shards[s]->Find(key);
}

const Database& Catalog::DatabaseOf(const MotionRef& motion) const {
  const Result<size_t> s = ShardOf(motion.key());
  return *impl_->shards[s.ok() ? *s : 0];
}

Status Catalog::ForEachMotion(const std::function<void(const MotionRef&)>& fn) const {
  Status first_damage;
  for (size_t s = 0; s < impl_->shards.size(); ++s) {
    Status damage = impl_->shards[s]->ForEachMotion(fn);
    if (!damage.ok() && first_damage.ok()) {
      first_damage =
          impl_->is_catalog_file
              ? damage.WithContext(impl_->path + ":" + std::to_string(impl_->entries[s].line))
              : damage;
    }
  }
  return first_damage;
}

std::vector<std::string> Catalog::Keys() const {
  if (!impl_->is_catalog_file) return impl_->shards[0]->Keys();
  std::vector<std::string> keys;
  keys.reserve(impl_->shard_of_key.size());
  for (const auto& [key, shard] : impl_->shard_of_key) keys.push_back(key);
  std::sort(keys.begin(), keys.end());
  return keys;
}

DatabaseStats Catalog::Stats() const {
  DatabaseStats total;
  for (const auto& shard : impl_->shards) {
    const DatabaseStats stats = shard->Stats();
    total.motion_count += stats.motion_count;
    total.damaged_motion_count += stats.damaged_motion_count;
    total.skeleton_count += stats.skeleton_count;
    total.fragment_count += stats.fragment_count;
    total.file_bytes += stats.file_bytes;
    total.live_bytes += stats.live_bytes;
    total.generation += stats.generation;
  }
  return total;
}

std::vector<std::string> Catalog::RejectedNewerState() const {
  std::vector<std::string> lines;
  for (size_t s = 0; s < impl_->shards.size(); ++s) {
    for (const std::string& line : impl_->shards[s]->RejectedNewerState()) {
      lines.push_back(impl_->is_catalog_file ? impl_->ShardName(s) + ": " + line : line);
    }
  }
  return lines;
}

Result<std::vector<FeaturelessMotion>> LeftOutMotions(const Catalog& catalog) {
  std::vector<FeaturelessMotion> all;
  for (size_t s = 0; s < catalog.shard_count(); ++s) {
    MOCAPDB_ASSIGN_OR_RETURN(std::vector<FeaturelessMotion> some, LeftOutMotions(catalog.shard(s)));
    std::move(some.begin(), some.end(), std::back_inserter(all));
  }
  std::sort(all.begin(), all.end(),
            [](const FeaturelessMotion& a, const FeaturelessMotion& b) { return a.key < b.key; });
  return all;
}

}  // namespace mocapdb
