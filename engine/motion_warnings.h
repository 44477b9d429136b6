// The warnings record of a motion extent (spec/format.md section 3.4.1): the
// BVH reader's non-fatal findings kept with the motion, right after the key
// bytes in the header region (so header_checksum covers them). Internal to
// engine/.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "engine/motion_access.h"
#include "mocapdb/status.h"

namespace mocapdb::internal {

// The record for `warnings`, as stored: at most kMaxStoredWarnings entries of
// at most kMaxWarningLength bytes; past that the last entry says how many
// were left out, and a longer warning is cut (with "...").
std::vector<std::byte> EncodeWarnings(std::span<const std::string> warnings);

// The warnings of a checked motion: empty without kFlagWarnings; Corruption
// naming the motion and offset when the record does not fit its region.
// Does not verify header_checksum (the caller does, or chooses not to).
Result<std::vector<std::string>> DecodeWarnings(const MotionAccess& motion);

}  // namespace mocapdb::internal
