// A PoseIndex built from every motion's feature sections (what Open did before
// the index was stored, and what StagePoseIndex stores): a motion is indexed
// when its features are current, else left out with its reason
// (spec/features.md 4.3); a damaged section is an error naming the motion.
// Internal to search/.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/pose_index.h"
#include "search/pose_index_section_internal.h"

namespace mocapdb::internal {

struct IndexFromFeatures {
  std::unique_ptr<PoseIndex> index;
  std::vector<StoredMotionStamp> stamps;  // every motion, by key
  std::vector<std::string> reread;        // by key
  uint64_t reused = 0;
};

// The content fingerprint a stored index vouches for the motion `key` of
// stamp `stamp`, or nullopt (then its poses are read to check its features).
using VouchedFingerprint =
    std::function<std::optional<uint64_t>(std::string_view key, uint64_t stamp)>;

// Over the motions of `snapshot`, read under `schema`.
Result<IndexFromFeatures> BuildIndexFromFeatures(const Database& db,
                                                 const DatabaseSnapshot& snapshot,
                                                 const FeatureSchema& schema,
                                                 const VouchedFingerprint& vouched);

}  // namespace mocapdb::internal
