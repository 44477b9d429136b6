// The bytes of a motion's feature section (spec/features.md section 4.1) and
// the section names of section 4. Encoding is pure; decoding checks every field
// of the section against what the caller expects (the motion and the schema)
// and returns a view into the bytes, or Corruption naming the motion, the
// section and the field.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/feature_extractor.h"
#include "mocapdb/feature_store.h"
#include "mocapdb/status.h"

namespace mocapdb {

inline constexpr std::string_view kFeatureSchemaSection = "features.schema";

// "features/" + 16 lower-case hex digits of H(key, SEED_KEY).
std::string FeatureSectionName(std::string_view key);

// A version 2 section; `content_fingerprint` is MotionContentFingerprint of
// the motion the features were computed from (section 4.2).
std::vector<std::byte> EncodeFeatureSection(std::string_view key, uint64_t schema_hash,
                                            uint64_t content_fingerprint,
                                            const MotionFeatures& features);

// What a reader expects the section to say.
struct FeatureSectionExpectation {
  std::string_view key;
  uint32_t dimensions = 0;
  uint32_t frame_count = 0;
  double frame_time = 0.0;
  uint64_t schema_hash = 0;
};

// Checks the bytes against themselves and the key (section 4.1): damage is
// Corruption naming `where` (e.g. "db.mocap: section features/..."), the
// offset and the field. A well-formed section may still be stale.
Result<FeatureSectionView> DecodeFeatureSection(std::span<const std::byte> bytes,
                                                std::string_view key, std::string_view where);

// Why a well-formed section does not describe the expected motion and schema
// (section 4.2, the content fingerprint aside: the caller compares that), or
// an empty string when its header agrees. Names the offset and the field.
std::string StaleHeaderReason(const FeatureSectionView& view,
                              const FeatureSectionExpectation& expect);

}  // namespace mocapdb
