// Verification of every checksum of one stored motion's data (Database::Check):
// the header region, then every compressed fragment, or every checksum unit of
// every uncompressed chunk. Internal to engine/.
#pragma once

#include <string>
#include <vector>

#include "engine/motion_access.h"

namespace mocapdb::internal {

// Appends one message per problem to *problems (when given) and returns the
// first as a Corruption (Ok when there is none).
Status VerifyMotionData(const MotionAccess& motion, std::vector<std::string>* problems);

}  // namespace mocapdb::internal
