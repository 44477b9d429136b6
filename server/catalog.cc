#include "server/catalog.h"

#include <filesystem>

#include "mocapdb/bvh_reader.h"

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

Status Catalog::AddResult(const std::string& bvh_path) {
  const std::string name = std::filesystem::path(bvh_path).filename().string();
  if (FindResult(name) != nullptr) {
    return Status::InvalidArgument(bvh_path + ": a result named '" + name + "' is already served");
  }
  MOCAPDB_ASSIGN_OR_RETURN(BvhDocument bvh, ReadBvhFile(bvh_path));
  const std::string sidecar_path = cli::SidecarPathFor(bvh_path);
  MOCAPDB_ASSIGN_OR_RETURN(cli::TransitionsSidecar sidecar, cli::ReadSidecar(sidecar_path));
  if (sidecar.frame_count != bvh.motion.frame_count) {
    return Status::InvalidArgument(sidecar_path + ": frame_count " +
                                   std::to_string(sidecar.frame_count) + ", but " + bvh_path +
                                   " has " + std::to_string(bvh.motion.frame_count) + " frames");
  }
  SynthesizedResult result{name, std::move(bvh.motion), std::move(sidecar), std::nullopt, {}};
  if (!result.sidecar.path.empty()) {
    MOCAPDB_ASSIGN_OR_RETURN(GroundPath path,
                             GroundPath::FromPoints(result.sidecar.path, sidecar_path + ": path"));
    if (result.motion.frame_count > 0) result.path_error = MeasurePathError(result.motion, path);
    result.path = std::move(path);
  }
  results_.push_back(std::move(result));
  return Status::Ok();
}

const SynthesizedResult* Catalog::FindResult(std::string_view name) const {
  for (const SynthesizedResult& result : results_) {
    if (result.name == name) return &result;
  }
  return nullptr;
}

Result<const PoseIndex*> Catalog::Poses() {
  if (!poses_) {
    MOCAPDB_ASSIGN_OR_RETURN(poses_, PoseIndex::Open(*db_));
  }
  return poses_.get();
}

}  // namespace mocapdb::server
