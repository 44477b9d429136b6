// The lossy bound in the skeleton's units (spec/format.md 5.3.1): metric
// lengths converted with the metres per unit the writer gives, else with the
// unit the rest-pose height names (spec/interchange.md 2.3). Internal to
// lossy/ and engine/.
#pragma once

#include <string_view>

#include "lossy/motion_quantizer.h"
#include "mocapdb/layout.h"
#include "mocapdb/motion.h"
#include "mocapdb/status.h"

namespace mocapdb::lossy {

struct ResolvedBound {
  LossyParameters parameters;    // skeleton units
  double metres_per_unit = 0.0;  // the skeleton's, NaN when not known
};

// InvalidArgument naming `key` when a metric length needs a unit that is
// neither given nor detected.
Result<ResolvedBound> ResolveLossyBound(const Motion& motion, const LossyOptions& options,
                                        std::string_view key);

// The rest pose's height: every rotation the identity, every position channel
// 0; the largest minus the smallest y of the joints and End Sites.
double RestPoseHeight(const Skeleton& skeleton);

}  // namespace mocapdb::lossy
