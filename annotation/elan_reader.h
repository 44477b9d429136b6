// ELAN .eaf reader (EAF 2.x to 3.0): every annotation of every tier becomes a
// phase whose channel is the tier id (FIELD-NOTES, "ELAN .eaf").
//
// - Tiers may appear in any order; PARENT_REF is resolved after all tiers are
//   read (an unknown parent or a cycle is an error).
// - Alignable annotations take their times from their time slots. A slot
//   without TIME_VALUE is interpolated as ELAN does: along the chain of
//   annotations of its tier that share slots (the children of a
//   Time_Subdivision parent), k unaligned slots between the aligned slots t0
//   and t1 get t0 + j * (t1 - t0) / (k + 1), j = 1..k. A chain that does not
//   reach an aligned slot in its tier falls back to the nearest aligned slots
//   before and after it in TIME_ORDER.
// - Reference annotations (Symbolic_Subdivision, Symbolic_Association; chains
//   of references too) take the span of the annotation they refer to; when
//   several annotations of one tier refer to the same parent, they split its
//   span into equal shares in PREVIOUS_ANNOTATION order.
// - Values are kept exactly as written (empty, leading spaces, any Unicode).
// - Times are microseconds; TIME_UNITS other than milliseconds is refused.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "annotation/xml_parser.h"
#include "mocapdb/annotation.h"
#include "mocapdb/status.h"

namespace mocapdb {

struct ElanTier {
  std::string id;
  std::string parent;  // empty for a top-level tier
  std::string linguistic_type;
  std::string constraint;  // "", "Time_Subdivision", "Included_In", "Symbolic_Subdivision",
                           // "Symbolic_Association"
  size_t aligned_count = 0;
  size_t reference_count = 0;
};

struct ElanDocument {
  std::string format;           // the FORMAT (or VERSION) attribute, such as "3.0"
  std::vector<ElanTier> tiers;  // in file order
  size_t time_slot_count = 0;
  size_t unaligned_slot_count = 0;     // slots without TIME_VALUE
  size_t interpolated_slot_count = 0;  // unaligned slots given a time
  size_t aligned_count = 0;
  size_t reference_count = 0;
  Annotations annotations;  // channel = tier id, one phase per annotation, file order
};

// `source_name` names the file in errors.
Result<ElanDocument> ReadElan(std::span<const char> bytes, std::string_view source_name,
                              const XmlLimits& limits = {});
Result<ElanDocument> ReadElanFile(const std::string& path, const XmlLimits& limits = {});

}  // namespace mocapdb
