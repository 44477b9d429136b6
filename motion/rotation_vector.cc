// The rotation vector of motion/rotation.h.
#include <cmath>

#include "motion/rotation.h"

namespace mocapdb::internal {

RotationVector LogRotation(const Quat& q) {
  const Quat c = Canonical(q);
  const double v = std::sqrt(double{c.x} * c.x + double{c.y} * c.y + double{c.z} * c.z);
  if (v < 1e-12) return {};
  const double angle = 2.0 * std::atan2(v, double{c.w});
  return {c.x * angle / v, c.y * angle / v, c.z * angle / v};
}

Quat ExpRotation(const RotationVector& r) {
  const double angle = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z);
  if (angle < 1e-12) return Quat::Identity();
  const double s = std::sin(angle / 2) / angle;
  return Quat{static_cast<float>(std::cos(angle / 2)), static_cast<float>(r.x * s),
              static_cast<float>(r.y * s), static_cast<float>(r.z * s)};
}

}  // namespace mocapdb::internal
