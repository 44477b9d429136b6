// BVH Euler angles <-> quaternions.
//
// Conventions (see also include/mocapdb/quaternion.h and spec/bvh.md section 4):
// - Angles are degrees. A joint's rotation channels, read in file order
//   c1 c2 c3 (position channels interleaved anywhere are skipped), compose as
//   R = R_c1 * R_c2 * R_c3 for column vectors: intrinsic rotations in the listed
//   order, equivalently extrinsic in the reverse order.
// - A joint has 0 to 3 rotation channels on distinct axes; 0 is the identity.
// - Arithmetic is double (composition with Eigen's Quaterniond and AngleAxisd; the
//   decomposition reads its own 3x3 matrix, measured faster, see euler.cc);
//   EulerToQuat rounds once to a canonical (w >= 0) float Quat.
// - QuatToEuler inverts EulerToQuat. With 3 channels every rotation has an
//   exact answer; the middle angle lies in [-90, 90] and the outer two in
//   (-180, 180]. At gimbal lock (middle angle +-90 degrees) the last angle is 0
//   and the first carries the whole remaining rotation, so the rotation still
//   composes back exactly. With 1 or 2 channels the answer is exact for every
//   rotation those channels can express (anything read from such a joint);
//   for other rotations it is a projection, not the nearest rotation.
// All functions are pure and thread-safe.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <span>

#include "mocapdb/quaternion.h"
#include "mocapdb/skeleton.h"
#include "motion/rotation.h"

namespace mocapdb {

// The rotation axes of a joint in file order: axes[0..count), 0 = x, 1 = y, 2 = z.
struct RotationOrder {
  std::array<uint8_t, 3> axes{};
  uint8_t count = 0;

  // The rotation channels of `channels`, in their order. REQUIRES: the
  // channels are distinct (SkeletonBuilder checks this).
  static RotationOrder Of(std::span<const Channel> channels);
};

// R = R_axes[0](degrees[0]) * ... * R_axes[count-1](degrees[count-1]).
// REQUIRES: degrees holds order.count values.
QuatD EulerToQuatD(const RotationOrder& order, const double* degrees);
// EulerToQuatD rounded to float and made canonical.
Quat EulerToQuat(const RotationOrder& order, const double* degrees);

// The rotation of a joint from one frame's values of all its channels
// (positions included, in channel order). REQUIRES: values.size() == channels.size().
Quat JointRotation(std::span<const Channel> channels, std::span<const double> values);

// Euler angles (degrees) in `order` that compose to q; writes order.count
// values. `q` need not be normalized (it is, in double, first).
void QuatToEuler(const Quat& q, const RotationOrder& order, double* degrees);
void QuatToEulerD(const QuatD& q, const RotationOrder& order, double* degrees);

// v rotated by q (double), for tests and forward kinematics checks.
std::array<double, 3> RotateD(const QuatD& q, const std::array<double, 3>& v);

}  // namespace mocapdb
