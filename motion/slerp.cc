#include <cmath>

#include "motion/rotation.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

// 1 / (i (2i + 1)) and i / (2i + 1) for i = 1..kTerms, folded at compile time
// (a division per term per sample would cost more than the series itself).
constexpr float kInverseProducts[kTerms] = {1.0f / 3,  1.0f / 10, 1.0f / 21,
                                            1.0f / 36, 1.0f / 55, 1.0f / 78};
constexpr float kRatios[kTerms] = {1.0f / 3, 2.0f / 5, 3.0f / 7, 4.0f / 9, 5.0f / 11, 6.0f / 13};

SeriesCoefficients CoefficientsFor(float t) {
  SeriesCoefficients c;
  const float t2 = t * t;
  for (int i = 0; i < kTerms; ++i) c.k[i] = t2 * kInverseProducts[i] - kRatios[i];
  return c;
}

// sin(t theta) / sin(theta) for y = cos(theta) - 1, by Horner's rule.
inline float SeriesWeight(const SeriesCoefficients& c, float t, float y) {
  float sum = 1.0f;
  for (int i = kTerms - 1; i >= 0; --i) sum = 1.0f + c.k[i] * y * sum;
  return t * sum;
}

// Quat is 16 bytes and 16-byte aligned: one SSE register (x86-64 always has
// SSE2); other targets take the scalar forms.
#if defined(__SSE2__)
inline float Dot(const Quat& a, const Quat& b) {
  __m128 p = _mm_mul_ps(_mm_load_ps(&a.w), _mm_load_ps(&b.w));
  p = _mm_add_ps(p, _mm_movehl_ps(p, p));
  p = _mm_add_ss(p, _mm_shuffle_ps(p, p, 1));
  return _mm_cvtss_f32(p);
}
inline void Blend(const Quat& a, float u, const Quat& b, float v, Quat* out) {
  _mm_store_ps(&out->w, _mm_add_ps(_mm_mul_ps(_mm_load_ps(&a.w), _mm_set1_ps(u)),
                                   _mm_mul_ps(_mm_load_ps(&b.w), _mm_set1_ps(v))));
}
#else
inline float Dot(const Quat& a, const Quat& b) {
  return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}
inline void Blend(const Quat& a, float u, const Quat& b, float v, Quat* out) {
  *out = Quat{u * a.w + v * b.w, u * a.x + v * b.x, u * a.y + v * b.y, u * a.z + v * b.z};
}
#endif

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
    uint32_t wide = 0;
    for (uint32_t i = 0; i < n; ++i) {
      const float magnitude = std::fabs(cosine[i]);
      const float y = magnitude - 1.0f;
      weight_from[i] = SeriesWeight(backward, 1.0f - t, y);
      weight_to[i] = std::copysign(SeriesWeight(forward, t, y), cosine[i]);
      wide += magnitude < kSeriesMinCos ? 1u : 0u;
    }
    if (wide != 0) {
      for (uint32_t i = 0; i < n; ++i) {
        const float magnitude = std::fabs(cosine[i]);
        if (magnitude >= kSeriesMinCos) continue;
        WideWeights(magnitude, t, &weight_from[i], &weight_to[i]);
        if (cosine[i] < 0.0f) weight_to[i] = -weight_to[i];
      }
    }
    for (uint32_t i = 0; i < n; ++i) {
      Blend(*from[start + i], weight_from[i], *to[start + i], weight_to[i], &out[start + i]);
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

namespace mocapdb {

Quat SlerpFromIdentity(const Quat& q, double t) {
  Quat c = Canonical(q);
  double v = std::sqrt(double{c.x} * c.x + double{c.y} * c.y + double{c.z} * c.z);
  if (v < 1e-12) return Quat::Identity();
  double half = std::atan2(v, double{c.w});
  double s = std::sin(t * half) / v;
  return Quat{static_cast<float>(std::cos(t * half)), static_cast<float>(c.x * s),
              static_cast<float>(c.y * s), static_cast<float>(c.z * s)};
}

}  // namespace mocapdb
