// The arithmetic of the pose cost and of a box's bound (spec/features.md
// section 6), shared by the block scan (pose_scan.cc) and the block tree
// (pose_block_tree.cc) so that both give the same bits as the brute force.
// Include only from files compiled with -ffp-contract=off (no FMA), inside
// functions cloned for AVX2: the always-inline helpers take the caller's
// target. Internal to select/.
#pragma once

#include <cstdint>

namespace mocapdb::internal::pose_kernels {

constexpr uint32_t kLanes = 8;

// Eight float lanes as a GCC vector: one AVX register in the AVX2 clone, two
// SSE registers in the default one, the same IEEE operations lane by lane.
typedef float Lanes __attribute__((vector_size(32)));

[[gnu::always_inline]] inline Lanes Load(const float* p) {
  Lanes v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}

// The fixed reduction of the eight lanes, shared by cost and bound.
[[gnu::always_inline]] inline float Reduce(Lanes acc) {
  return ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
}

[[gnu::always_inline]] inline float Cost(const float* q, const float* x, uint32_t stride) {
  Lanes acc = {};
  for (uint32_t d = 0; d < stride; d += kLanes) {
    Lanes diff = Load(q + d) - Load(x + d);
    acc += diff * diff;
  }
  return Reduce(acc);
}

// Each lane's term is at most the term of any row inside [lo, hi], and float
// rounding is monotone, so the bound never exceeds a row's cost (nor, for a
// box inside [lo, hi], that box's bound).
[[gnu::always_inline]] inline float Bound(const float* q, const float* lo, const float* hi,
                                          uint32_t stride) {
  Lanes acc = {};
  const Lanes zero = {};
  for (uint32_t d = 0; d < stride; d += kLanes) {
    Lanes qv = Load(q + d);
    Lanes below = Load(lo + d) - qv;
    Lanes above = qv - Load(hi + d);
    Lanes diff = below > above ? below : above;
    diff = diff > zero ? diff : zero;
    acc += diff * diff;
  }
  return Reduce(acc);
}

}  // namespace mocapdb::internal::pose_kernels
