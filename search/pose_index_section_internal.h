// The bytes of the stored pose index, the section `features.pose-index`
// (spec/features.md section 7): a PoseIndex's rows, boxes and block tree as
// they lie in memory, so that opening one maps them instead of building them,
// with a table of every motion of the database (indexed or left out, and the
// stamps that say whether it is still current).
//
// Encoding is pure. Decoding checks the header, the lengths and the checksum
// of the metadata (everything but the rows and boxes: O(motions + blocks)
// bytes) and returns arrays that borrow the section's bytes; damage is
// Corruption naming `where` (the file and section), the offset and the field.
// Internal to search/.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/pose_index.h"
#include "mocapdb/status.h"

namespace mocapdb::internal {

inline constexpr std::string_view kPoseIndexSection = "features.pose-index";

// One motion of the database as the index saw it: its stamp
// (Database::StoredContentChecksum) and, when indexed, the content
// fingerprint of the features it indexed (spec/features.md 4.2).
struct StoredMotionStamp {
  std::string key;
  uint64_t stamp = 0;
  uint64_t fingerprint = 0;  // 0 when left out
};

// What a decoded section says beyond the index itself.
struct DecodedPoseIndex {
  uint64_t schema_hash = 0;
  uint64_t built_generation = 0;          // of the state the index was built from
  std::vector<StoredMotionStamp> stamps;  // every motion, by key
};

struct PoseIndexStore {
  // REQUIRES: `stamps` hold every motion of `index` (indexed and left out)
  // once, by key.
  static std::vector<std::byte> Encode(const PoseIndex& index, uint64_t schema_hash,
                                       uint64_t built_generation,
                                       std::span<const StoredMotionStamp> stamps);
  // The index of `bytes` (borrowed: they must outlive it) under `schema`,
  // whose dimensions it must have.
  static Result<std::unique_ptr<PoseIndex>> Decode(std::span<const std::byte> bytes,
                                                   const FeatureSchema& schema,
                                                   std::string_view where,
                                                   DecodedPoseIndex* decoded);
  // The index's private state, for the code that opens and stages it.
  static PoseIndex::Impl& ImplOf(PoseIndex& index) { return *index.impl_; }
};

}  // namespace mocapdb::internal
