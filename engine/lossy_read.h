// The executor of a read plan for lossy motions (Database::Get; spec/format.md
// 5.3 and 6.5): per frame block, each fragment's header checked once, then
// only the segments holding the asked frames decoded, and only the asked
// columns, into per-thread scratch, and copied out. Also the whole-fragment
// decode Check and Compact verify with, and the lossy record. Internal to
// engine/.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/compressed_read.h"
#include "engine/motion_access.h"
#include "engine/read_plan.h"
#include "format/file_format.h"

namespace mocapdb::internal {

// Runs scratch.plan (made by PlanRead). REQUIRES: !scratch.plan.empty(), a
// lossy motion.
Status ReadLossy(const MotionAccess& motion, ReadScratch& scratch);

// Decodes every segment of fragment `index` (of joint `joint`) into *raw
// (raw_length bytes, chunks as in spec 3.7), checked as ReadLossy checks.
Status LoadLossyFragment(const MotionAccess& motion, uint32_t index, uint32_t joint,
                         const VaryingCounts& counts, bool verify, std::vector<std::byte>* raw);

// The lossy record of a checked lossy motion, its fields checked (spec
// 3.4.2); does not verify header_checksum (the caller does).
Result<file_format::LossyRecord> ReadLossyRecord(const MotionAccess& motion);

}  // namespace mocapdb::internal
