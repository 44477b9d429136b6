// Reading a whole input file (BVH text, ELAN and ANVIL XML) with the checks
// every input gets before a byte is allocated (spec/limits.md section 7):
// the path must name a regular file (after following symbolic links; a FIFO
// is opened without blocking and refused, a device is refused, never read),
// and its size must not pass `max_bytes`.
#pragma once

#include <cstdint>
#include <string>

#include "mocapdb/status.h"

namespace mocapdb {

// The default limit of one input file: 4 GiB.
inline constexpr uint64_t kMaxInputFileBytes = uint64_t{4} << 30;

// The bytes of `path`. NotFound if it does not exist, InvalidArgument if it is
// not a regular file or is larger than `max_bytes`, IOError on a read error;
// every message names the path.
Result<std::string> ReadInputFile(const std::string& path, uint64_t max_bytes = kMaxInputFileBytes);

}  // namespace mocapdb
