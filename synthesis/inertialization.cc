#include "synthesis/inertialization.h"

#include <cmath>
#include <numbers>

namespace mocapdb::internal {
namespace {

RotationVector Scaled(const RotationVector& v, double s) { return {v.x * s, v.y * s, v.z * s}; }
RotationVector Sum(const RotationVector& a, const RotationVector& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
RotationVector Difference(const RotationVector& a, const RotationVector& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}

// The angular velocity (rotation vector per second) from pose a to pose b.
RotationVector AngularVelocity(const Quat& a, const Quat& b, double dt) {
  return Scaled(LogRotation(Multiply(b, Conjugate(a))), 1.0 / dt);
}

}  // namespace

Inertializer::Inertializer(size_t joints, double halflife_seconds)
    : damping_(2.0 * std::numbers::ln2 / halflife_seconds), x0_(joints), v0_(joints) {}

double Inertializer::OffsetAt(double x0, double v0, double t) const {
  return std::exp(-damping_ * t) * (x0 + (v0 + damping_ * x0) * t);
}

double Inertializer::VelocityAt(double x0, double v0, double t) const {
  return std::exp(-damping_ * t) * (v0 - (v0 + damping_ * x0) * damping_ * t);
}

RotationVector Inertializer::OffsetAt(size_t j, double t) const {
  return {OffsetAt(x0_[j].x, v0_[j].x, t), OffsetAt(x0_[j].y, v0_[j].y, t),
          OffsetAt(x0_[j].z, v0_[j].z, t)};
}

RotationVector Inertializer::VelocityAt(size_t j, double t) const {
  return {VelocityAt(x0_[j].x, v0_[j].x, t), VelocityAt(x0_[j].y, v0_[j].y, t),
          VelocityAt(x0_[j].z, v0_[j].z, t)};
}

void Inertializer::Switch(std::span<const Quat> old_next, std::span<const Quat> old_after,
                          std::span<const Quat> new_first, std::span<const Quat> new_after,
                          const double (&heights)[4], double frame_time) {
  for (size_t j = 0; j < x0_.size(); ++j) {
    const Quat shown = Multiply(ExpRotation(OffsetAt(j, elapsed_)), old_next[j]);
    const RotationVector offset = LogRotation(Multiply(shown, Conjugate(new_first[j])));
    const RotationVector velocity =
        Sum(VelocityAt(j, elapsed_),
            Difference(AngularVelocity(old_next[j], old_after[j], frame_time),
                       AngularVelocity(new_first[j], new_after[j], frame_time)));
    x0_[j] = offset;
    v0_[j] = velocity;
  }
  const double shown_height = heights[0] + OffsetAt(height_x0_, height_v0_, elapsed_);
  const double height_velocity = VelocityAt(height_x0_, height_v0_, elapsed_) +
                                 (heights[1] - heights[0]) / frame_time -
                                 (heights[3] - heights[2]) / frame_time;
  height_x0_ = shown_height - heights[2];
  height_v0_ = height_velocity;
  elapsed_ = 0.0;
}

Quat Inertializer::Apply(size_t j, const Quat& q) const {
  return Canonical(Normalized(Multiply(ExpRotation(OffsetAt(j, elapsed_)), q)));
}

double Inertializer::ApplyHeight(double h) const {
  return h + OffsetAt(height_x0_, height_v0_, elapsed_);
}

}  // namespace mocapdb::internal
