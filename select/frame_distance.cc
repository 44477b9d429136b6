#include "mocapdb/frame_distance.h"

#include <cmath>
#include <string>

#include "motion/euler.h"
#include "select/angle_kernel_internal.h"

namespace mocapdb {

FrameMetric FrameMetric::AllJoints(uint32_t joint_count) {
  FrameMetric metric;
  metric.joints_.resize(joint_count);
  for (uint32_t j = 0; j < joint_count; ++j) metric.joints_[j] = j;
  metric.weights_.assign(joint_count, 1.0f);
  metric.min_joint_count_ = joint_count;
  return metric;
}

Result<FrameMetric> FrameMetric::Subset(std::span<const JointWeight> joints, uint32_t joint_count) {
  if (joints.empty()) return Status::InvalidArgument("a frame metric needs at least one joint");
  FrameMetric metric;
  std::vector<bool> seen(joint_count, false);
  for (const JointWeight& entry : joints) {
    if (entry.joint >= joint_count) {
      return Status::InvalidArgument("joint " + std::to_string(entry.joint) +
                                     " is outside a skeleton of " + std::to_string(joint_count) +
                                     " joints");
    }
    if (seen[entry.joint]) {
      return Status::InvalidArgument("joint " + std::to_string(entry.joint) + " is listed twice");
    }
    if (!(entry.weight >= 0.0f) || !std::isfinite(entry.weight)) {
      return Status::InvalidArgument("joint " + std::to_string(entry.joint) +
                                     ": a weight must be finite and >= 0");
    }
    seen[entry.joint] = true;
    metric.joints_.push_back(entry.joint);
    metric.weights_.push_back(entry.weight);
    metric.min_joint_count_ = std::max(metric.min_joint_count_, entry.joint + 1);
  }
  return metric;
}

double FrameDistance(const FrameMetric& metric, std::span<const Quat> a, std::span<const Quat> b) {
  double sum = 0.0;
  for (size_t i = 0; i < metric.size(); ++i) {
    const Quat& p = a[metric.joints()[i]];
    const Quat& q = b[metric.joints()[i]];
    sum +=
        metric.weights()[i] * select_internal::KernelAngle(p.w, p.x, p.y, p.z, q.w, q.x, q.y, q.z);
  }
  return sum;
}

double ReferenceGeodesicAngle(const Quat& a, const Quat& b) {
  return GeodesicAngleD(ToQuatD(a), ToQuatD(b));
}

double ReferenceFrameDistance(const FrameMetric& metric, std::span<const Quat> a,
                              std::span<const Quat> b) {
  double sum = 0.0;
  for (size_t i = 0; i < metric.size(); ++i) {
    uint32_t j = metric.joints()[i];
    sum += static_cast<double>(metric.weights()[i]) * ReferenceGeodesicAngle(a[j], b[j]);
  }
  return sum;
}

}  // namespace mocapdb
