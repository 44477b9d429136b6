#include "lossy/lossy_units.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "lossy/vertex_error.h"

namespace mocapdb::lossy {
namespace {

// spec/interchange.md 2.3: the heights that name a unit.
double DetectedMetresPerUnit(double height) {
  if (height >= 0.5 && height <= 2.5) return 1.0;
  if (height >= 50 && height <= 250) return 0.01;
  if (height >= 500 && height <= 2500) return 0.001;
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

double RestPoseHeight(const Skeleton& skeleton) {
  const size_t joints = skeleton.joint_count();
  const std::vector<Vec3> zero(skeleton.translated_joints().size());
  std::vector<double> y(joints, 0.0);
  double lo = INFINITY, hi = -INFINITY;
  for (size_t j = 0; j < joints; ++j) {
    const Joint& joint = skeleton.joint(j);
    const double local = LocalTranslation(joint, zero.data()).y;
    y[j] = (joint.parent < 0 ? 0.0 : y[joint.parent]) + local;
    lo = std::min(lo, y[j]);
    hi = std::max(hi, y[j]);
  }
  for (const EndSite& site : skeleton.end_sites()) {
    const double at = y[site.parent] + site.offset.y;
    lo = std::min(lo, at);
    hi = std::max(hi, at);
  }
  return hi - lo;
}

Result<ResolvedBound> ResolveLossyBound(const Motion& motion, const LossyOptions& options,
                                        std::string_view key) {
  ResolvedBound out;
  const bool metric = options.error.metres_per_unit > 0 || options.shell.metres_per_unit > 0;
  double metres = options.skeleton_metres_per_unit;
  if (!(metres > 0)) metres = std::numeric_limits<double>::quiet_NaN();
  if (metric && std::isnan(metres)) {
    const double height = RestPoseHeight(*motion.skeleton);
    metres = DetectedMetresPerUnit(height);
    if (std::isnan(metres)) {
      return Status::InvalidArgument(
          "motion '" + std::string(key) +
          "': a lossy bound in metric units needs the skeleton's "
          "unit, and its rest pose is " +
          std::to_string(height) +
          " units tall, which names none (spec/interchange.md 2.3); give the skeleton's unit "
          "(import --unit; cmu for the classic CMU rig) or the bound in skeleton units "
          "(lossy:0.0005u:0.15u)");
    }
  }
  auto in_units = [&](const Length& length) {
    return length.metres_per_unit > 0 ? length.value * length.metres_per_unit / metres
                                      : length.value;
  };
  out.parameters.bound = in_units(options.error);
  out.parameters.shell = in_units(options.shell);
  out.metres_per_unit = metres;
  return out;
}

}  // namespace mocapdb::lossy
