// Internal to select/: the float geodesic-angle formula shared by the frame
// distance and the DTW kernel, written so that loops over it vectorise (no
// calls, no branches: every `?:` becomes a blend).
//
// For unit quaternions a and b whose rotations differ by theta, with
// lo = min(|a-b|^2, |a+b|^2) and hi = max(...) (q and -q are one rotation),
//   theta = 4 * atan(t),  t = sqrt(lo / hi) in [0, 1].
// Unlike 2 * acos(|a . b|) this keeps full relative precision for tiny angles
// (float acos returns 0 for a true 1e-5 rad). Cephes' atanf reduces t above
// tan(pi/8) to (t - 1) / (t + 1); both forms come from s = sqrt(lo * hi) with a
// single division:
//   t = s / hi,   (t - 1) / (t + 1) = (lo - hi) / (lo + hi + 2 s),
// so each angle costs one square root and one division.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace mocapdb::select_internal {

// mask ? a : b for a mask of all ones or all zeros, as bit operations.
inline float Select(uint32_t mask, float a, float b) {
  return std::bit_cast<float>((std::bit_cast<uint32_t>(a) & mask) |
                              (std::bit_cast<uint32_t>(b) & ~mask));
}

// The geodesic angle from diff_sq = |a - b|^2 and sum_sq = |a + b|^2.
inline float AngleFromSquares(float diff_sq, float sum_sq) {
  float lo = std::min(diff_sq, sum_sq);
  // The floor keeps a degenerate (zero) quaternion from a damaged view finite.
  float hi = std::max(std::max(diff_sq, sum_sq), 1e-30f);
  float s = std::sqrt(lo * hi);
  // The operands are selected by bit masks and divided once: with `?:` the
  // compiler turns one division of selected operands into two divisions.
  uint32_t reduce = lo > 0.171572875f * hi ? ~0u : 0u;  // t > tan(pi/8)
  float x = Select(reduce, lo - hi, s) / Select(reduce, lo + hi + 2.0f * s, hi);
  float z = x * x;
  // Cephes atanf on [-tan(pi/8), tan(pi/8)]: relative error below 2e-7.
  float p = (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z -
             3.33329491539e-1f) *
                z * x +
            x;
  return 4.0f * (p + Select(reduce, 0.78539816339f, 0.0f));
}

inline float KernelAngle(float aw, float ax, float ay, float az, float bw, float bx, float by,
                         float bz) {
  float dw = aw - bw, dx = ax - bx, dy = ay - by, dz = az - bz;
  float sw = aw + bw, sx = ax + bx, sy = ay + by, sz = az + bz;
  return AngleFromSquares(dw * dw + dx * dx + dy * dy + dz * dz,
                          sw * sw + sx * sx + sy * sy + sz * sz);
}

// The chordal distance min(|a - b|, |a + b|) = sqrt(2 - 2 |a . b|) for unit
// quaternions (JointDistance::kQuaternionChord): one dot product and one
// square root, no division.
inline float KernelChord(float aw, float ax, float ay, float az, float bw, float bx, float by,
                         float bz) {
  const float dot = std::fabs(aw * bw + ax * bx + ay * by + az * bz);
  return std::sqrt(std::max(2.0f - 2.0f * dot, 0.0f));
}

// The per-joint kernels as types, for loops templated on the metric: the
// metric is chosen once per row, and each instantiation vectorises alone.
struct GeodesicAngleKernel {
  static float Apply(float aw, float ax, float ay, float az, float bw, float bx, float by,
                     float bz) {
    return KernelAngle(aw, ax, ay, az, bw, bx, by, bz);
  }
};
struct QuaternionChordKernel {
  static float Apply(float aw, float ax, float ay, float az, float bw, float bx, float by,
                     float bz) {
    return KernelChord(aw, ax, ay, az, bw, bx, by, bz);
  }
};

}  // namespace mocapdb::select_internal
