// The pose index of a catalog: every shard's features read in parallel and
// indexed as one, so normalisation uses the statistics of the whole library
// and k-best ties break by key, then frame, as for one database.
#include "catalog/catalog_impl.h"
#include "catalog/parallel_for.h"
#include "mocapdb/feature_store.h"

namespace mocapdb {

Result<std::unique_ptr<PoseIndex>> Catalog::OpenPoseIndex() const {
  const Impl& impl = *impl_;
  if (!impl.is_catalog_file) return PoseIndex::Open(*impl.shards[0]);
  const size_t count = impl.shards.size();
  std::vector<Result<FeatureSchema>> schemas(count, Status::NotFound(""));
  std::vector<std::vector<PoseIndexMotion>> motions(count);
  std::vector<std::vector<LeftOutMotion>> left_out(count);
  std::vector<Status> failures(count);
  ParallelFor(count, [&](size_t s) {
    const Database& db = *impl.shards[s];
    const std::string where = impl.path + ":" + std::to_string(impl.entries[s].line);
    schemas[s] = LoadFeatureSchema(db);
    if (!schemas[s].ok()) {
      failures[s] = schemas[s].status().IsNotFound()
                        ? Status::NotFound(where + ": " + db.path() +
                                           ": no features (run mocapdb features " + db.path() + ")")
                        : schemas[s].status().WithContext(where);
      return;
    }
    failures[s] =
        PoseIndex::CollectMotions(db, *schemas[s], &motions[s], &left_out[s]).WithContext(where);
  });
  for (const Status& failure : failures) MOCAPDB_RETURN_IF_ERROR(failure);
  std::vector<PoseIndexMotion> all_motions;
  std::vector<LeftOutMotion> all_left_out;
  for (size_t s = 0; s < count; ++s) {
    if (schemas[s]->Hash() != schemas[0]->Hash()) {
      return Status::InvalidArgument(
          impl.path + ": " + impl.entries[0].location + " (line " +
          std::to_string(impl.entries[0].line) + ") and " + impl.entries[s].location + " (line " +
          std::to_string(impl.entries[s].line) + ") store different feature schemas");
    }
    std::move(motions[s].begin(), motions[s].end(), std::back_inserter(all_motions));
    std::move(left_out[s].begin(), left_out[s].end(), std::back_inserter(all_left_out));
  }
  MOCAPDB_ASSIGN_OR_RETURN(PhaseIndex phases, OpenPhaseIndex());
  return PoseIndex::Build(*schemas[0], std::move(all_motions), std::move(all_left_out),
                          std::move(phases));
}

}  // namespace mocapdb
