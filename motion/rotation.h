// Rotation math of the motion model, in one place: the geodesic angle between two
// rotations, the shorter arc, slerp (of one rotation, of many joints with one weight, and
// from the identity), the rotation vector (log and exp), and the double-precision
// quaternion the references use. Internal (not installed); GeodesicAngle in float is
// public in mocapdb/quaternion.h, and select/angle_kernel_internal.h holds the vectorized
// kernel DTW runs, checked against GeodesicAngleD by tests/select.
//
// Slerp of a sampled pose (spec/sampling.md section 3):
// Slerp(a, b, t) = sin((1-t) theta)/sin(theta) a + s sin(t theta)/sin(theta) b
// with cos(theta) = |a.b| and s the sign of a.b (the shorter arc). The two
// weights are the series of Eberly ("A fast and accurate algorithm for
// computing SLERP", 2011) in x - 1 = cos(theta) - 1, whose coefficients depend
// only on t: one sample computes them once for every joint, and each joint
// costs a few multiply-adds instead of acos and three sines. The series is
// used for cos(theta) >= kSeriesMinCos, where six terms are exact to float
// precision (each term is below 0.05 times the one before); wider pairs (a
// seam between unlike frames, a turn of more than 51 degrees in one frame)
// take the trigonometric form in double.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "mocapdb/quaternion.h"

namespace mocapdb {

// A double-precision quaternion, w first, for conversions and for tests that
// compare within tolerances float cannot resolve.
struct QuatD {
  double w = 1.0;
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

// The geodesic angle in radians between two rotations, computed in double
// (2 * atan2(|vec(r)|, |w(r)|), r = a * conj(b)); q and -q are equal. Inline:
// the reference DTW calls it for every cell and joint.
inline double GeodesicAngleD(const QuatD& a, const QuatD& b) {
  const double rw = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;  // r = a * conj(b)
  const double rx = -a.w * b.x + a.x * b.w - a.y * b.z + a.z * b.y;
  const double ry = -a.w * b.y + a.x * b.z + a.y * b.w - a.z * b.x;
  const double rz = -a.w * b.z - a.x * b.y + a.y * b.x + a.z * b.w;
  return 2.0 * std::atan2(std::sqrt(rx * rx + ry * ry + rz * rz), std::fabs(rw));
}
inline QuatD ToQuatD(const Quat& q) { return QuatD{q.w, q.x, q.y, q.z}; }

// Spherical interpolation from the identity towards `q` (taken the short way):
// the rotation about q's axis by fraction t of q's angle, in double.
Quat SlerpFromIdentity(const Quat& q, double t);

namespace internal {

inline constexpr float kSeriesMinCos = 0.9f;

// out[i] = Slerp(*from[i], *to[i], t) for i < count. REQUIRES: 0 <= t <= 1,
// unit quaternions.
void SlerpJoints(const Quat* const* from, const Quat* const* to, uint32_t count, float t,
                 Quat* out);

// One slerp (the same arithmetic as SlerpJoints).
Quat Slerp(const Quat& from, const Quat& to, float t);

inline Vec3 Lerp(const Vec3& a, const Vec3& b, float t) {
  return Vec3{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)};
}

// The rotation vector (axis times angle, radians) of q taken the short way,
// and back.
struct RotationVector {
  double x = 0.0, y = 0.0, z = 0.0;
};
RotationVector LogRotation(const Quat& q);
Quat ExpRotation(const RotationVector& v);

}  // namespace internal
}  // namespace mocapdb
