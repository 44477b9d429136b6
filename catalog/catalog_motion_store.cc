// CatalogMotionStore: selection over a catalog reads each candidate from the
// shard that holds it, through that shard's own DatabaseMotionStore (and its
// view cache).
#include "mocapdb/catalog.h"

namespace mocapdb {

Result<uint32_t> CatalogMotionStore::CatalogSkeletonId(size_t shard,
                                                       const MotionRef& motion) const {
  const std::pair<size_t, uint32_t> local{shard, motion.skeleton_id()};
  if (const auto found = skeleton_ids_.find(local); found != skeleton_ids_.end()) {
    return found->second;
  }
  MOCAPDB_ASSIGN_OR_RETURN(std::shared_ptr<const Skeleton> skeleton,
                           catalog_.shard(shard).GetSkeleton(motion));
  uint32_t id = 0;
  while (id < skeletons_.size() && !(*skeletons_[id] == *skeleton)) ++id;
  if (id == skeletons_.size()) skeletons_.push_back(std::move(skeleton));
  skeleton_ids_.emplace(local, id);
  return id;
}

Result<MotionRef> CatalogMotionStore::Find(std::string_view key) const {
  if (!catalog_.is_catalog_file()) return catalog_.shard(0).Find(key);
  MOCAPDB_ASSIGN_OR_RETURN(const size_t shard, catalog_.ShardOf(key));
  MOCAPDB_ASSIGN_OR_RETURN(MotionRef motion, catalog_.shard(shard).Find(key));
  MOCAPDB_ASSIGN_OR_RETURN(const uint32_t skeleton_id, CatalogSkeletonId(shard, motion));
  return MotionRef::Describe(motion.key(), motion.frame_count(), motion.joint_count(),
                             motion.translated_count(), motion.frame_time(), skeleton_id);
}

Result<std::pair<DatabaseMotionStore*, MotionRef>> CatalogMotionStore::Stored(
    const MotionRef& motion) {
  MOCAPDB_ASSIGN_OR_RETURN(const size_t shard, catalog_.ShardOf(motion.key()));
  std::unique_ptr<DatabaseMotionStore>& store = stores_[shard];
  if (!store) store = std::make_unique<DatabaseMotionStore>(catalog_.shard(shard));
  if (motion.valid()) return std::pair{store.get(), motion};
  // A description from Find above: the shard's own ref reads the bytes.
  MOCAPDB_ASSIGN_OR_RETURN(MotionRef stored, catalog_.shard(shard).Find(motion.key()));
  return std::pair{store.get(), std::move(stored)};
}

Status CatalogMotionStore::FillWindow(const MotionRef& motion, FrameRange frames,
                                      const FrameMetric& metric, MotionWindow* window) {
  MOCAPDB_ASSIGN_OR_RETURN(auto stored, Stored(motion));
  return stored.first->FillWindow(stored.second, frames, metric, window);
}

Result<Motion> CatalogMotionStore::Fetch(const MotionRef& motion, FrameRange frames) {
  MOCAPDB_ASSIGN_OR_RETURN(auto stored, Stored(motion));
  return stored.first->Fetch(stored.second, frames);
}

}  // namespace mocapdb
