// The distance between two poses: the sum over joints of the geodesic angle
// between corresponding rotations (the paper's similarity metric), over every
// joint or a chosen subset with weights.
//
//   d(a, b) = sum over (joint j, weight w) of w * theta(a[j], b[j])
//   theta   = the angle in radians, in [0, pi], of the rotation a[j]^-1 b[j]
//
// q and -q are the same rotation (theta = 0); theta is computed by a formula
// that keeps full relative precision for tiny angles (select/dtw.h and
// spec/selection.md give it). Poses are spans of one Quat per joint of the
// skeleton, indexed by joint.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "mocapdb/quaternion.h"
#include "mocapdb/status.h"

namespace mocapdb {

struct JointWeight {
  uint32_t joint = 0;
  float weight = 1.0f;
};

// Which joints a distance compares and how much each counts. Immutable;
// cheap to copy for the skeleton sizes of motion capture.
class FrameMetric {
 public:
  // Every joint of a skeleton of `joint_count` joints, each with weight 1.
  static FrameMetric AllJoints(uint32_t joint_count);
  // The listed joints, in this order, with their weights. InvalidArgument for
  // an empty list, a joint >= joint_count, a repeated joint, or a weight that is
  // negative or not finite.
  static Result<FrameMetric> Subset(std::span<const JointWeight> joints, uint32_t joint_count);

  size_t size() const { return joints_.size(); }
  std::span<const uint32_t> joints() const { return joints_; }
  std::span<const float> weights() const { return weights_; }
  // The smallest skeleton this metric applies to (max joint + 1).
  uint32_t min_joint_count() const { return min_joint_count_; }

 private:
  std::vector<uint32_t> joints_;
  std::vector<float> weights_;
  uint32_t min_joint_count_ = 0;
};

// d(a, b) in float arithmetic summed in double, by the DTW kernel's formula.
// REQUIRES: a.size() and b.size() >= metric.min_joint_count().
double FrameDistance(const FrameMetric& metric, std::span<const Quat> a, std::span<const Quat> b);

// The same in double precision with the other robust formula,
// 2 * atan2(|vec(r)|, |w(r)|) with r = a * conj(b): the reference that tests
// and benchmarks hold the fast paths to.
double ReferenceFrameDistance(const FrameMetric& metric, std::span<const Quat> a,
                              std::span<const Quat> b);

// The reference angle alone (double, 2 * atan2 form).
double ReferenceGeodesicAngle(const Quat& a, const Quat& b);

}  // namespace mocapdb
