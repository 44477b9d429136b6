// Catalog: many database files read as one library (spec/catalog.md).
//
// A catalog file lists databases (paths relative to its folder, absolute
// paths or URLs, which go to Database::Open unchanged). Opening it opens
// every entry read-only, in parallel, and refuses a catalog whose entries
// share a motion key. A catalog then answers every read as one database
// holding all the motions would: Find routes a key to the shard holding it,
// the phase index is the shards' indexes merged (one dictionary, hits in key
// order), the pose index combines every shard's features with the
// statistics of all of them, and CatalogMotionStore lets a Selector read
// candidates from whichever shard holds them.
//
// A database path opens as a catalog of one (OpenDatabaseOrCatalog), which
// reads exactly as the Database does, with nothing built at open.
//
// Thread safety: every method is const and may be called from any number of
// threads at once. The shards are never refreshed: reads see each file's
// committed state as of Open. Views, refs and indexes taken from a catalog are
// valid while it is open.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/feature_store.h"
#include "mocapdb/motion_store.h"
#include "mocapdb/phase_index.h"
#include "mocapdb/pose_index.h"
#include "mocapdb/status.h"

namespace mocapdb {

// The first line of every catalog file, version 1 (spec/catalog.md section 1).
inline constexpr std::string_view kCatalogMagic = "mocapdb-catalog";
inline constexpr std::string_view kCatalogHeader = "mocapdb-catalog 1";

// One entry of a catalog file.
struct CatalogEntry {
  std::string location;  // as written in the file
  std::string resolved;  // what Database::Open is given (relative paths resolved)
  uint32_t line = 0;     // 1-based line in the catalog file
};

// True when `path` is a local file that starts with kCatalogMagic; false for
// a URL, a database or a file that cannot be read (its open reports why).
bool IsCatalogFile(const std::string& path);

class Catalog {
 public:
  // Opens the catalog file at `path` and every database it lists, read-only.
  // Errors name the catalog file and line (spec/catalog.md section 2).
  static Result<std::unique_ptr<Catalog>> Open(const std::string& path);
  // A catalog file (IsCatalogFile) as Open does, anything else as a catalog
  // of the one database Database::Open(path) gives.
  static Result<std::unique_ptr<Catalog>> OpenDatabaseOrCatalog(const std::string& path);
  // A catalog of one database, already open. REQUIRES: db != nullptr.
  static std::unique_ptr<Catalog> OfDatabase(std::unique_ptr<Database> db);
  ~Catalog();
  Catalog(const Catalog&) = delete;
  Catalog& operator=(const Catalog&) = delete;

  // The catalog file, or the path of the database of a catalog of one.
  const std::string& path() const;
  // False for a catalog of one database (OfDatabase, OpenDatabaseOrCatalog).
  bool is_catalog_file() const;

  size_t shard_count() const;
  const CatalogEntry& entry(size_t shard) const;
  const Database& shard(size_t shard) const;
  // The shard kept alive by the pointer, for a caller that outlives the catalog.
  std::shared_ptr<const Database> shared_shard(size_t shard) const;

  // The shard holding `key`; NotFound ("CATALOG: no motion 'KEY'") if none.
  Result<size_t> ShardOf(std::string_view key) const;
  // The motion stored under `key`, found in its shard. Read it (Get,
  // Rotations, ReadMotion...) through DatabaseOf(ref).
  Result<MotionRef> Find(std::string_view key) const;
  // The shard a ref from Find or ForEachMotion belongs to.
  const Database& DatabaseOf(const MotionRef& motion) const;
  // Every sound motion, shard by shard in the catalog's order (each in its
  // directory order). Returns the first shard's damage (Corruption naming the
  // shard) after visiting everything sound.
  Status ForEachMotion(const std::function<void(const MotionRef&)>& fn) const;
  // The keys of every shard, sorted bytewise.
  std::vector<std::string> Keys() const;
  // Every shard's Database::Stats summed; generation is the sum too (it only
  // says whether anything changed). Skeletons are counted per shard.
  DatabaseStats Stats() const;
  // Each shard's Database::RejectedNewerState lines, prefixed by its location.
  std::vector<std::string> RejectedNewerState() const;

  // The phase index of the whole library (spec/catalog.md section 3): the one
  // database's own for a catalog of one; the shards' indexes merged in memory
  // on the first call otherwise (InvalidArgument if two shards annotate one
  // key). Frames of hits come from the shard holding the key. Valid while the
  // catalog is open.
  Result<PhaseIndex> OpenPhaseIndex() const;
  // The pose index of the whole library: every shard's features (read in
  // parallel) with combined statistics, the motions left out, and the merged
  // phase index for PoseSearchOptions::filter. The shards must store one
  // feature schema. Valid while the catalog is open.
  Result<std::unique_ptr<PoseIndex>> OpenPoseIndex() const;

 private:
  struct Impl;
  explicit Catalog(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// LeftOutMotions (pose_index_store.h) over every shard, by key.
Result<std::vector<FeaturelessMotion>> LeftOutMotions(const Catalog& catalog);

// A MotionStore over a catalog: Find routes by key and every read goes to the
// shard holding the motion (a DatabaseMotionStore per shard, made when first
// needed). Skeleton ids are a shard's own, so for a catalog file Find gives a
// MotionRef::Describe whose skeleton_id is the catalog's: equal for equal
// skeletons in any shard, as one database shares them; take the current
// motion of a selection from this Find too. Borrows `catalog`, which must
// outlive it. Not thread-safe; one per thread.
class CatalogMotionStore : public MotionStore {
 public:
  explicit CatalogMotionStore(const Catalog& catalog) : catalog_(catalog) {}
  Result<MotionRef> Find(std::string_view key) const override;
  Status FillWindow(const MotionRef& motion, FrameRange frames, const FrameMetric& metric,
                    MotionWindow* window) override;
  Result<Motion> Fetch(const MotionRef& motion, FrameRange frames) override;

 private:
  // The shard's store and its own ref for `motion`.
  Result<std::pair<DatabaseMotionStore*, MotionRef>> Stored(const MotionRef& motion);
  Result<uint32_t> CatalogSkeletonId(size_t shard, const MotionRef& motion) const;

  const Catalog& catalog_;
  std::unordered_map<size_t, std::unique_ptr<DatabaseMotionStore>> stores_;
  // (shard, shard's skeleton id) -> the catalog's id, an index into skeletons_.
  mutable std::map<std::pair<size_t, uint32_t>, uint32_t> skeleton_ids_;
  mutable std::vector<std::shared_ptr<const Skeleton>> skeletons_;
};

}  // namespace mocapdb
