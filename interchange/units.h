// The unit rule of spec/interchange.md section 2: which scale a writer applies
// to every length, and what it says about the unit of the file it writes.
#pragma once

#include <string>
#include <string_view>

#include "mocapdb/motion.h"
#include "mocapdb/motion_files.h"
#include "mocapdb/status.h"

namespace mocapdb::interchange {

struct AppliedUnit {
  double scale = 1.0;  // multiplies every length written
  std::string name;    // the unit named or detected, "scale" for --scale, "" when unknown
  // Metres per unit of the lengths as written: 1 after a conversion to metres,
  // the detected factor for lengths left in a detected unit, NaN when unknown.
  double metres_per_unit = 1.0;
};

// One frame of `motion`'s skeleton with every rotation the identity and the
// position channels of frame `frame` (0 when the motion has no such frame):
// the rest pose whose world positions are the forward kinematics of
// include/mocapdb/kinematics.h, like every other pose.
Motion RestPose(const Motion& motion, uint32_t frame);

// The height of the rest pose with position channels 0: the largest minus the
// smallest y of the joints and End Sites.
double RestPoseHeight(const Motion& motion);

// The scale and unit for writing `motion` as `format` (`source` names it in errors).
Result<AppliedUnit> ResolveUnit(const Motion& motion, MotionFileFormat format,
                                const MotionFileOptions& options, std::string_view source);

}  // namespace mocapdb::interchange
