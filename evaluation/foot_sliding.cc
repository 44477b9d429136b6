// Foot sliding under the contact rule of spec/evaluation.md section 2.
#include <algorithm>
#include <cmath>
#include <limits>

#include "mocapdb/motion_evaluation.h"
#include "motion/kinematics.h"

namespace mocapdb {
namespace {

// Thigh plus shin: the OFFSET lengths from the foot up to, not including, the
// upper leg.
Result<double> ChainLength(const Skeleton& skeleton, uint32_t foot, uint32_t upleg) {
  double length = 0.0;
  for (int32_t j = static_cast<int32_t>(foot); j != static_cast<int32_t>(upleg);
       j = skeleton.joint(static_cast<size_t>(j)).parent) {
    if (j < 0) {
      return Status::InvalidArgument("foot joint '" + skeleton.joint(foot).name +
                                     "' does not hang below '" + skeleton.joint(upleg).name + "'");
    }
    const Vec3& o = skeleton.joint(static_cast<size_t>(j)).offset;
    length += std::sqrt(double{o.x} * o.x + double{o.y} * o.y + double{o.z} * o.z);
  }
  return length;
}

}  // namespace

Result<FootSlidingReport> MeasureFootSliding(const Motion& motion, const FeatureBinding& binding,
                                             const ContactRule& rule) {
  if (!(motion.frame_time > 0)) {
    return Status::InvalidArgument("foot sliding: the frame time is not positive");
  }
  const Skeleton& skeleton = *motion.skeleton;
  const uint32_t feet[2] = {binding.joint("left_foot"), binding.joint("right_foot")};
  const char* roles[2] = {"left_foot", "right_foot"};
  MOCAPDB_ASSIGN_OR_RETURN(double left,
                           ChainLength(skeleton, feet[0], binding.joint("left_upleg")));
  MOCAPDB_ASSIGN_OR_RETURN(double right,
                           ChainLength(skeleton, feet[1], binding.joint("right_upleg")));
  FootSlidingReport report;
  report.leg_length = (left + right) / 2;

  const std::vector<Vec3> positions = GlobalPositions(motion, {0, motion.frame_count});
  const size_t joints = motion.joint_count();
  report.ground = std::numeric_limits<double>::infinity();
  for (uint32_t f = 0; f < motion.frame_count; ++f) {
    for (uint32_t foot : feet) {
      report.ground = std::min(report.ground, double{positions[f * joints + foot].y});
    }
  }
  const double height_limit = report.ground + rule.height_fraction * report.leg_length;
  const double speed_limit = rule.speed_fraction * report.leg_length;
  for (int side = 0; side < 2; ++side) {
    FootSliding foot{roles[side], skeleton.joint(feet[side]).name};
    double speed_sum = 0.0;
    for (uint32_t f = 1; f < motion.frame_count; ++f) {
      const Vec3& p = positions[f * joints + feet[side]];
      const Vec3& q = positions[(f - 1) * joints + feet[side]];
      const double speed = std::hypot(double{p.x} - q.x, double{p.z} - q.z) / motion.frame_time;
      if (p.y > height_limit || speed > speed_limit) continue;
      ++foot.contact_frames;
      speed_sum += speed;
      foot.max_speed = std::max(foot.max_speed, speed);
      foot.distance += speed * motion.frame_time;
    }
    if (foot.contact_frames > 0) foot.mean_speed = speed_sum / foot.contact_frames;
    report.feet.push_back(std::move(foot));
  }
  if (motion.frame_count == 0) report.ground = 0.0;
  return report;
}

}  // namespace mocapdb
