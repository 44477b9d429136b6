// The pose and joint-velocity jump at transitions (spec/evaluation.md
// section 3), with the medians of the same measures over the other frames.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "mocapdb/motion_evaluation.h"
#include "motion/rotation.h"

namespace mocapdb {
namespace {

// Joint j's angular velocity over the step f-1 -> f (rotation vector / s).
internal::RotationVector StepVelocity(const Motion& motion, uint32_t f, uint32_t j) {
  internal::RotationVector r =
      internal::LogRotation(Multiply(motion.rotation(f, j), Conjugate(motion.rotation(f - 1, j))));
  return {r.x / motion.frame_time, r.y / motion.frame_time, r.z / motion.frame_time};
}

TransitionJump JumpAt(const Motion& motion, uint32_t t) {
  TransitionJump jump{t, 0.0, 0.0};
  const uint32_t joints = static_cast<uint32_t>(motion.joint_count());
  for (uint32_t j = 0; j < joints; ++j) {
    const internal::RotationVector step = internal::LogRotation(
        Multiply(motion.rotation(t, j), Conjugate(motion.rotation(t - 1, j))));
    jump.pose_jump += std::sqrt(step.x * step.x + step.y * step.y + step.z * step.z);
    const internal::RotationVector after = StepVelocity(motion, t + 1, j);
    const internal::RotationVector before = StepVelocity(motion, t - 1, j);
    jump.velocity_jump += std::sqrt((after.x - before.x) * (after.x - before.x) +
                                    (after.y - before.y) * (after.y - before.y) +
                                    (after.z - before.z) * (after.z - before.z));
  }
  return jump;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + middle, values.end());
  if (values.size() % 2 == 1) return values[middle];
  const double upper = values[middle];
  return (*std::max_element(values.begin(), values.begin() + middle) + upper) / 2;
}

}  // namespace

TransitionReport MeasureTransitions(const Motion& motion, std::span<const uint32_t> transitions) {
  TransitionReport report;
  const uint32_t n = motion.frame_count;
  std::vector<bool> near_transition(n, false);
  for (uint32_t t : transitions) {
    // In 64 bits: t + 2 wraps for a t near 2^32 (a frame given by hand), which would then read
    // and write outside the motion.
    if (t < 2 || uint64_t{t} + 2 > n) {
      report.unmeasured.push_back(t);
      continue;
    }
    report.transitions.push_back(JumpAt(motion, t));
    for (uint32_t f = t - 1; f <= t + 1; ++f) near_transition[f] = true;
  }
  std::vector<double> poses, velocities;
  for (uint32_t t = 2; t + 2 <= n; ++t) {
    if (near_transition[t]) continue;
    const TransitionJump ordinary = JumpAt(motion, t);
    poses.push_back(ordinary.pose_jump);
    velocities.push_back(ordinary.velocity_jump);
  }
  report.median_pose_change = Median(std::move(poses));
  report.median_velocity_change = Median(std::move(velocities));
  return report;
}

}  // namespace mocapdb
