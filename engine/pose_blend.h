// The blends of a sampled pose (spec/sampling.md section 3): slerp of many
// joints' rotations with one weight, lerp of positions. Internal to engine/.
//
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

#include <cstdint>

#include "mocapdb/quaternion.h"

namespace mocapdb::internal {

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

}  // namespace mocapdb::internal
