// Internal: an EAF document as read by the SAX handler (elan_reader.cc),
// before tiers, time slots and references are resolved (elan_resolve.cc).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "annotation/elan_reader.h"
#include "mocapdb/status.h"

namespace mocapdb::elan {

inline constexpr uint32_t kNone = UINT32_MAX;

struct RawTier {
  std::string id;
  std::string parent;
  std::string linguistic_type;
};

struct RawAnnotation {
  uint32_t tier = 0;
  bool aligned = true;
  uint32_t slot1 = kNone;  // alignable: indices into RawDocument::slots
  uint32_t slot2 = kNone;
  std::string id;
  std::string ref;       // reference: ANNOTATION_REF
  std::string previous;  // reference: PREVIOUS_ANNOTATION, may be empty
  std::string value;
};

struct RawDocument {
  std::string format;
  std::vector<std::optional<int64_t>> slots;  // microseconds; nullopt: unaligned
  std::unordered_map<std::string, uint32_t> slot_ids;
  std::vector<RawTier> tiers;
  std::unordered_map<std::string, uint32_t> tier_ids;
  std::unordered_map<std::string, std::string> constraints;  // linguistic type -> constraint
  std::vector<RawAnnotation> annotations;
};

// Resolves tiers, interpolates unaligned slots and computes every span.
// `source` names the file in errors.
Result<ElanDocument> Resolve(RawDocument raw, std::string_view source);

}  // namespace mocapdb::elan
