// The executor of a read plan for uncompressed motions (Database::Get): column
// chunks copied straight from the map into the caller's buffers, block by
// block, frame-major rows written two joints at a time (row_scatter.h), and,
// when verifying, every checksum unit of spec 3.7 (the whole chunk, or in
// version 2 its 256-frame stripes) hashed in the same pass over the bytes and
// checked as soon as it has been copied. Internal to engine/.
#pragma once

#include <cstdint>

#include "engine/motion_access.h"
#include "engine/motion_geometry.h"
#include "engine/read_plan.h"

namespace mocapdb::internal {

// Runs scratch.plan (made by PlanRead). REQUIRES: !scratch.plan.empty().
Status ReadUncompressed(const MotionAccess& motion, ReadScratch& scratch);

// The stored checksum of (varying ordinal, block, unit).
uint64_t StoredUnitChecksum(const MotionAccess& motion, const ChecksumUnits& units,
                            uint32_t ordinal, uint32_t block, uint32_t unit);
// Checksum unit `unit` of stored column `column` in block `block`.
struct UnitPlace {
  uint32_t column = 0;
  uint32_t block = 0;
  uint32_t unit = 0;
};
// The Corruption for a unit whose bytes do not match: file offset, motion,
// column, block and (striped) frames.
Status UnitMismatch(const MotionAccess& motion, const ColumnRef& ref, const ChecksumUnits& units,
                    const UnitPlace& place);

}  // namespace mocapdb::internal
