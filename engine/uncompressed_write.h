// The writer of uncompressed motions (spec/format.md 3.7): every varying
// column's chunks at the places the motion plan gives, and the checksum of
// every checksum unit in the chunk checksum table. Internal to engine/.
#pragma once

#include <cstddef>

#include "engine/motion_geometry.h"
#include "mocapdb/motion.h"

namespace mocapdb::internal {

// REQUIRES: `data` holds plan.data_length zeroed bytes, `table` the checksum
// table (varying columns x blocks x units.per_block u64s).
void WriteUncompressedChunks(const Motion& motion, const MotionPlan& plan,
                             const ChecksumUnits& units, std::byte* data, std::byte* table);

}  // namespace mocapdb::internal
