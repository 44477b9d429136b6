// The arithmetic of one lossy value (spec/format.md 5.3.2): range reduction
// per column and fragment (clip) and per segment, quantization to b bits, and
// the rebuilt w of a drop-w rotation. The encoder measures its error with
// these same functions, so what it measures is what a reader decodes.
// Everything is binary32 in the order the spec writes it. Internal to lossy/.
#pragma once

#include <cmath>
#include <cstdint>

#include "format/file_format_lossy.h"
#include "mocapdb/quaternion.h"

namespace mocapdb::lossy {

// Per column and segment, per component: [qmin / 255, (qmin + qext) / 255] of
// the clip-normalized values.
struct SegmentRange {
  uint8_t qmin[3] = {0, 0, 0};
  uint8_t qext[3] = {0, 0, 0};
};

inline float Normalize(float value, float cmin, float cext) {
  return cext > 0.0f ? (value - cmin) / cext : 0.0f;
}

// The affine map of one component in one segment (spec 5.3.2), computed once
// per column and segment so that a sample costs a multiply and an add:
// v = base + step * k.
struct ComponentMap {
  float base = 0.0f;
  float step = 0.0f;
};

inline ComponentMap MapOf(float cmin, float cext, uint8_t qmin, uint8_t qext, uint32_t bits) {
  const float smin = static_cast<float>(qmin) / 255.0f;
  const float sext = static_cast<float>(qext) / 255.0f;
  const float low = cmin + cext * smin;
  const float span = cext * sext;
  if (bits == 0) return ComponentMap{low + span * 0.5f, 0.0f};
  return ComponentMap{low, span / static_cast<float>((uint32_t{1} << bits) - 1)};
}

inline float Decode(const ComponentMap& map, uint32_t k) {
  return map.base + map.step * static_cast<float>(k);
}

// The k of `bits` bits whose decoded value is nearest to `value`.
inline uint32_t Encode(float value, const ComponentMap& map, uint32_t bits) {
  if (bits == 0 || !(map.step > 0.0f)) return 0;
  const double top = static_cast<double>((uint32_t{1} << bits) - 1);
  const double k = std::nearbyint((static_cast<double>(value) - map.base) / map.step);
  return static_cast<uint32_t>(std::fmin(std::fmax(k, 0.0), top));
}

// x, y, z of the rotation with w >= 0 (q and -q are one rotation).
inline void DropW(const Quat& q, float xyz[3]) {
  const float sign = q.w < 0.0f ? -1.0f : 1.0f;
  xyz[0] = sign * q.x;
  xyz[1] = sign * q.y;
  xyz[2] = sign * q.z;
}

// The rotation of x, y, z with w rebuilt (spec 5.3.2).
inline Quat RebuildW(float x, float y, float z) {
  const float d = x * x + y * y + z * z;
  if (d >= 1.0f) {
    const float n = std::sqrt(d);
    return Quat{0.0f, x / n, y / n, z / n};
  }
  return Quat{std::sqrt(1.0f - d), x, y, z};
}

}  // namespace mocapdb::lossy
