// Inertialization of a switch between two clips (spec/path-synthesis.md
// section 2, step 4): at the switch, per joint, the rotation offset from the
// new clip's pose to the pose the output would have shown had the old clip
// gone on, and the offset's velocity; afterwards the offset decays by a
// critically damped spring and is applied on top of the new clip. The same
// for one scalar (the root height). Internal to select/.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "mocapdb/quaternion.h"
#include "motion/rotation.h"

namespace mocapdb::internal {

class Inertializer {
 public:
  Inertializer(size_t joints, double halflife_seconds);

  // A switch. `old_next` and `old_after` are the old clip's next two poses
  // (placement applied), `new_first` and `new_after` the new clip's first two,
  // `frame_time` the time between poses, `height_*` the root heights of the
  // same four frames. The offset active now (at `elapsed()`) is folded in.
  // REQUIRES: every span has joints() rotations.
  void Switch(std::span<const Quat> old_next, std::span<const Quat> old_after,
              std::span<const Quat> new_first, std::span<const Quat> new_after,
              const double (&heights)[4], double frame_time);

  // The output rotation of joint j for the clip's rotation q at the current
  // time, and the root height for height h.
  Quat Apply(size_t j, const Quat& q) const;
  double ApplyHeight(double h) const;
  // Moves the current time on by dt seconds.
  void Advance(double dt) { elapsed_ += dt; }
  double elapsed() const { return elapsed_; }
  size_t joints() const { return x0_.size(); }

 private:
  // The spring's offset and velocity at time t for initial (x0, v0).
  double OffsetAt(double x0, double v0, double t) const;
  double VelocityAt(double x0, double v0, double t) const;
  RotationVector OffsetAt(size_t j, double t) const;
  RotationVector VelocityAt(size_t j, double t) const;

  double damping_;  // y = 2 ln 2 / halflife
  std::vector<RotationVector> x0_, v0_;
  double height_x0_ = 0.0, height_v0_ = 0.0;
  double elapsed_ = 0.0;
};

}  // namespace mocapdb::internal
