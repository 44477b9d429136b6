// Encodes a Motion into a motion extent (spec/format.md sections 3.3 to 3.8
// and 5), the write half of Database::Put: the plan of the stored units
// (PlanMotion, motion_geometry.h), the header region (column table,
// constants, key, warnings), then the writer of the storage kind:
// uncompressed_write.h (chunks and their checksum table) or
// compressed_write.h (fragments and the fragment table). Internal to engine/.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "format/file_format.h"
#include "mocapdb/layout.h"
#include "mocapdb/motion.h"
#include "mocapdb/status.h"

namespace mocapdb::internal {

struct EncodedMotion {
  std::vector<std::byte> extent;   // a multiple of 64 bytes
  file_format::MotionEntry entry;  // extent_offset 0 and no entry checksum until placed
};

// Checks a key (1 to 4096 bytes), a layout and a motion's sizes.
Status ValidatePut(std::string_view key, const Motion& motion, const Layout& layout);

// REQUIRES: ValidatePut(key, motion, layout) is ok. `warnings` are kept in the
// header region (motion_warnings.h); none leaves the entry as version 2 wrote it.
// A lossy layout measures its error against `motion`; `inherited` (the record
// of the lossy motion `motion` was decoded from, on a relayout) is added to it.
Result<EncodedMotion> EncodeMotion(std::string_view key, const Motion& motion, const Layout& layout,
                                   uint32_t skeleton_id, std::span<const std::string> warnings = {},
                                   const file_format::LossyRecord* inherited = nullptr);

// Sets extent_offset and the entry checksum.
void PlaceEntry(file_format::MotionEntry* entry, uint64_t extent_offset);
void SealEntry(file_format::MotionEntry* entry);

}  // namespace mocapdb::internal
