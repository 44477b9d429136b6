// Quat and Vec3: the value types of stored motion, and their conventions.
//
// Conventions (every module follows them):
// - A Quat is a unit rotation quaternion stored as four float32 in the order
//   w, x, y, z (16 bytes, 16-byte aligned). Eigen's Quaternionf stores x, y, z, w:
//   inside the library, convert with ToEigen/FromEigen (motion/eigen_conversions.h,
//   not installed), never by reinterpreting memory.
// - Multiplication is the Hamilton product; a * b rotates by b first, then a,
//   when applied to column vectors: v' = q v q*.
// - q and -q are the same rotation. Stored quaternions are canonical: w >= 0
//   (Canonical() flips the sign otherwise), so |q1 - q2| is a usable distance
//   for most pairs; distance functions must still treat q and -q as equal.
// - BVH Euler channels c1 c2 c3 (degrees) compose as R = R_c1 * R_c2 * R_c3
//   (intrinsic rotations in the listed order); see motion/euler.h.
// - Positions are float32 in the BVH file's units.
#pragma once

#include <cmath>

namespace mocapdb {

struct alignas(16) Quat {
  float w = 1.0f;
  float x = 0.0f;
  float y = 0.0f;
  float z = 0.0f;

  static constexpr Quat Identity() { return Quat{1.0f, 0.0f, 0.0f, 0.0f}; }
};
static_assert(sizeof(Quat) == 16);

struct Vec3 {
  float x = 0.0f;
  float y = 0.0f;
  float z = 0.0f;
};
static_assert(sizeof(Vec3) == 12);

inline bool operator==(const Quat& a, const Quat& b) {
  return a.w == b.w && a.x == b.x && a.y == b.y && a.z == b.z;
}
inline bool operator==(const Vec3& a, const Vec3& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}

// The Hamilton product a * b.
inline Quat Multiply(const Quat& a, const Quat& b) {
  return Quat{
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

inline Quat Conjugate(const Quat& q) { return Quat{q.w, -q.x, -q.y, -q.z}; }

// q or -q, whichever has w >= 0 (for w == 0 the first non-zero of x, y, z is made positive).
inline Quat Canonical(const Quat& q) {
  bool flip =
      q.w < 0.0f ||
      (q.w == 0.0f && (q.x < 0.0f || (q.x == 0.0f && (q.y < 0.0f || (q.y == 0.0f && q.z < 0.0f)))));
  return flip ? Quat{-q.w, -q.x, -q.y, -q.z} : q;
}

inline Quat Normalized(const Quat& q) {
  float n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (!(n > 0.0f)) return Quat::Identity();
  return Quat{q.w / n, q.x / n, q.y / n, q.z / n};
}

// Rotates v by the unit quaternion q.
inline Vec3 Rotate(const Quat& q, const Vec3& v) {
  // t = 2 * cross(q.xyz, v); v' = v + w t + cross(q.xyz, t)
  float tx = 2.0f * (q.y * v.z - q.z * v.y);
  float ty = 2.0f * (q.z * v.x - q.x * v.z);
  float tz = 2.0f * (q.x * v.y - q.y * v.x);
  return Vec3{v.x + q.w * tx + (q.y * tz - q.z * ty), v.y + q.w * ty + (q.z * tx - q.x * tz),
              v.z + q.w * tz + (q.x * ty - q.y * tx)};
}

// The geodesic angle in radians, in [0, pi], between two unit rotations; q and -q
// are equal. Robust near zero: 2 * atan2(|vec(r)|, |w(r)|) with r = a * conj(b),
// never acos of a dot product (which returns 0 for a true 1e-5 rad in float32).
inline float GeodesicAngle(const Quat& a, const Quat& b) {
  Quat r = Multiply(a, Conjugate(b));
  float v = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z);
  return 2.0f * std::atan2(v, std::fabs(r.w));
}

}  // namespace mocapdb
