#include <algorithm>

#include "mocapdb/feature_store.h"
#include "search/pose_index_from_features_internal.h"
#include "search/pose_index_impl_internal.h"

namespace mocapdb::internal {

Result<IndexFromFeatures> BuildIndexFromFeatures(const Database& db,
                                                 const DatabaseSnapshot& snapshot,
                                                 const FeatureSchema& schema,
                                                 const VouchedFingerprint& vouched) {
  IndexFromFeatures out;
  std::vector<PoseIndexMotion> motions;
  std::vector<LeftOutMotion> left_out;
  Status failure;
  Status listed = db.ForEachMotion(
      [&](const MotionRef& ref) {
        if (!failure.ok()) return;
        Result<uint64_t> stamp = db.StoredContentChecksum(ref);
        if (!stamp.ok()) {
          failure = stamp.status();
          return;
        }
        const std::optional<uint64_t> fingerprint = vouched(ref.key(), *stamp);
        Result<FeatureSectionView> view =
            fingerprint ? ReadMotionFeaturesOfFingerprint(db, ref, schema, *fingerprint)
                        : ReadMotionFeatures(db, ref, schema);
        // Missing, stale or frameless features leave the motion out, said why; damage fails.
        Result<std::optional<std::string>> why = WhyNotSearchable(db, ref, schema, view);
        if (!why.ok()) {
          failure = why.status();
          return;
        }
        if (fingerprint && !*why) {
          ++out.reused;
        } else {
          out.reread.emplace_back(ref.key());
        }
        if (*why) {
          left_out.push_back({std::string(ref.key()), std::move(**why)});
          out.stamps.push_back({std::string(ref.key()), *stamp, 0});
          return;
        }
        out.stamps.push_back({std::string(ref.key()), *stamp, view->content_fingerprint});
        const size_t first = size_t{view->first_complete} * view->dimensions;
        motions.push_back(
            {std::string(ref.key()), view->first_complete, view->complete_count,
             view->values.subspan(first, size_t{view->complete_count} * view->dimensions),
             view->stats});
      },
      snapshot);
  if (!failure.ok()) return failure;
  MOCAPDB_RETURN_IF_ERROR(listed);
  MOCAPDB_ASSIGN_OR_RETURN(out.index, PoseIndex::Build(schema, std::move(motions)));
  auto by_key = [](const auto& a, const auto& b) { return a.key < b.key; };
  std::sort(left_out.begin(), left_out.end(), by_key);
  std::sort(out.stamps.begin(), out.stamps.end(), by_key);
  std::sort(out.reread.begin(), out.reread.end());
  PoseIndexStore::ImplOf(*out.index).left_out = std::move(left_out);
  return out;
}

}  // namespace mocapdb::internal
