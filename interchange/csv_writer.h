// CSV of a motion (spec/interchange.md section 5): a header naming each column
// (`Hips.x` ...), then one line per frame of world positions or local rotations.
#pragma once

#include <string>

#include "interchange/units.h"
#include "mocapdb/motion.h"
#include "mocapdb/motion_files.h"
#include "mocapdb/status.h"

namespace mocapdb::interchange {

Result<std::string> EncodeCsv(const Motion& motion, const MotionFileOptions& options,
                              const AppliedUnit& unit);

}  // namespace mocapdb::interchange
