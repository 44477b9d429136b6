#include "server/catalog.h"

namespace mocapdb::server {

Result<std::unique_ptr<Catalog>> Catalog::Open(const std::string& path) {
  MOCAPDB_ASSIGN_OR_RETURN(std::unique_ptr<Database> db, Database::Open(path));
  MOCAPDB_ASSIGN_OR_RETURN(PhaseIndex index, PhaseIndex::Open(*db));
  const uint64_t generation = db->Stats().generation;
  return std::unique_ptr<Catalog>(new Catalog(std::move(db), std::move(index), generation));
}

Status Catalog::Follow() {
  MOCAPDB_RETURN_IF_ERROR(db_->Refresh());
  const uint64_t generation = db_->Stats().generation;
  if (generation == generation_) return Status::Ok();
  MOCAPDB_ASSIGN_OR_RETURN(PhaseIndex index, PhaseIndex::Open(*db_));
  index_ = std::move(index);
  poses_.reset();
  generation_ = generation;
  return Status::Ok();
}

Result<const PoseIndex*> Catalog::Poses() {
  if (!poses_) {
    MOCAPDB_ASSIGN_OR_RETURN(poses_, PoseIndex::Open(*db_));
  }
  return poses_.get();
}

}  // namespace mocapdb::server
