#include "engine/pose_blend.h"

#include <cmath>

namespace mocapdb::internal {
namespace {

constexpr int kTerms = 6;
// Joints blended per pass: the per-joint cosines and weights live on the stack.
constexpr uint32_t kBatch = 64;

// k_i(t) = t^2 / (i (2i + 1)) - i / (2i + 1), i = 1..kTerms: the ratio of
// consecutive terms of sin(t theta) / sin(theta) divided by (x - 1).
struct SeriesCoefficients {
  float k[kTerms];
};

SeriesCoefficients CoefficientsFor(float t) {
  SeriesCoefficients c;
  const float t2 = t * t;
  for (int i = 1; i <= kTerms; ++i) {
    c.k[i - 1] = t2 / static_cast<float>(i * (2 * i + 1)) -
                 static_cast<float>(i) / static_cast<float>(2 * i + 1);
  }
  return c;
}

// sin(t theta) / sin(theta) for y = cos(theta) - 1, by Horner's rule.
inline float SeriesWeight(const SeriesCoefficients& c, float t, float y) {
  float sum = 1.0f;
  for (int i = kTerms - 1; i >= 0; --i) sum = 1.0f + c.k[i] * y * sum;
  return t * sum;
}

inline float Dot(const Quat& a, const Quat& b) {
  return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}

// The weights of a pair too far apart for the series, in double.
void WideWeights(double cosine, double t, float* weight_from, float* weight_to) {
  const double theta = std::acos(cosine < 1.0 ? cosine : 1.0);
  const double sine = std::sin(theta);
  *weight_from = static_cast<float>(std::sin((1.0 - t) * theta) / sine);
  *weight_to = static_cast<float>(std::sin(t * theta) / sine);
}

}  // namespace

void SlerpJoints(const Quat* const* from, const Quat* const* to, uint32_t count, float t,
                 Quat* out) {
  const SeriesCoefficients forward = CoefficientsFor(t);
  const SeriesCoefficients backward = CoefficientsFor(1.0f - t);
  float cosine[kBatch], weight_from[kBatch], weight_to[kBatch];
  for (uint32_t start = 0; start < count; start += kBatch) {
    const uint32_t n = count - start < kBatch ? count - start : kBatch;
    for (uint32_t i = 0; i < n; ++i) cosine[i] = Dot(*from[start + i], *to[start + i]);
    // Branch-free over the batch so that the compiler vectorizes it.
    bool any_wide = false;
    for (uint32_t i = 0; i < n; ++i) {
      const float sign = cosine[i] < 0.0f ? -1.0f : 1.0f;
      const float y = sign * cosine[i] - 1.0f;
      weight_from[i] = SeriesWeight(backward, 1.0f - t, y);
      weight_to[i] = sign * SeriesWeight(forward, t, y);
      any_wide |= sign * cosine[i] < kSeriesMinCos;
    }
    if (any_wide) {
      for (uint32_t i = 0; i < n; ++i) {
        const float magnitude = std::fabs(cosine[i]);
        if (magnitude >= kSeriesMinCos) continue;
        WideWeights(magnitude, t, &weight_from[i], &weight_to[i]);
        if (cosine[i] < 0.0f) weight_to[i] = -weight_to[i];
      }
    }
    for (uint32_t i = 0; i < n; ++i) {
      const Quat& a = *from[start + i];
      const Quat& b = *to[start + i];
      const float u = weight_from[i], v = weight_to[i];
      out[start + i] =
          Quat{u * a.w + v * b.w, u * a.x + v * b.x, u * a.y + v * b.y, u * a.z + v * b.z};
    }
  }
}

Quat Slerp(const Quat& from, const Quat& to, float t) {
  const Quat* a = &from;
  const Quat* b = &to;
  Quat out;
  SlerpJoints(&a, &b, 1, t, &out);
  return out;
}

}  // namespace mocapdb::internal
