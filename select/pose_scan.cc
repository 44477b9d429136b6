#include <algorithm>
#include <limits>

#include "select/pose_scan_internal.h"

namespace mocapdb::internal {
namespace {

constexpr uint32_t kLanes = 8;

// The fixed reduction of the eight lanes, shared by cost and bound.
[[gnu::always_inline]] inline float Reduce(const float* acc) {
  return ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
}

[[gnu::always_inline]] inline float Cost(const float* q, const float* x, uint32_t stride) {
  float acc[kLanes] = {};
  for (uint32_t d = 0; d < stride; d += kLanes) {
    for (uint32_t l = 0; l < kLanes; ++l) {
      float diff = q[d + l] - x[d + l];
      acc[l] += diff * diff;
    }
  }
  return Reduce(acc);
}

// Each lane's term is at most the term of any row inside [lo, hi], and float
// rounding is monotone, so the bound never exceeds a row's cost.
[[gnu::always_inline]] inline float Bound(const float* q, const float* lo, const float* hi,
                                          uint32_t stride) {
  float acc[kLanes] = {};
  for (uint32_t d = 0; d < stride; d += kLanes) {
    for (uint32_t l = 0; l < kLanes; ++l) {
      float below = lo[d + l] - q[d + l];
      float above = q[d + l] - hi[d + l];
      float diff = std::max(std::max(below, above), 0.0f);
      acc[l] += diff * diff;
    }
  }
  return Reduce(acc);
}

}  // namespace

float TopK::threshold() const {
  return full() ? best_.back().cost : std::numeric_limits<float>::infinity();
}

void TopK::Offer(float cost, uint64_t row, int64_t segment) {
  if (full()) {
    const ScoredRow& worst = best_.back();
    if (cost > worst.cost || (cost == worst.cost && row > worst.row)) return;
  }
  auto at = std::upper_bound(best_.begin(), best_.end(), ScoredRow{cost, row, segment},
                             [](const ScoredRow& a, const ScoredRow& b) {
                               return a.cost < b.cost || (a.cost == b.cost && a.row < b.row);
                             });
  best_.insert(at, ScoredRow{cost, row, segment});
  if (best_.size() > k_) best_.pop_back();
}

float RowCost(const float* query, const float* row, uint32_t stride) {
  return Cost(query, row, stride);
}

// Cloned for AVX2 (chosen at load time); the arithmetic is the same IEEE
// operations in the same order in both clones (no FMA: -ffp-contract=off).
__attribute__((target_clones("avx2", "default"))) void ScanPieces(
    const ScanData& data, std::span<const float> query, std::span<const RowPiece> pieces,
    bool use_bounds, std::optional<std::chrono::steady_clock::time_point> deadline, TopK* top,
    ScanCounters* counters) {
  const float* q = query.data();
  const uint32_t stride = data.stride;
  uint64_t checks = 0;
  for (const RowPiece& piece : pieces) {
    uint64_t r = piece.begin;
    while (r < piece.end) {
      if (deadline && (++checks & 15) == 0 && std::chrono::steady_clock::now() > *deadline) {
        counters->budget_exhausted = true;
        return;
      }
      const uint64_t large = r / 64;
      const uint64_t large_end = std::min(piece.end, (large + 1) * 64);
      if (use_bounds && top->full() &&
          Bound(q, data.lo64 + large * stride, data.hi64 + large * stride, stride) >
              top->threshold()) {
        r = large_end;
        continue;
      }
      while (r < large_end) {
        const uint64_t small = r / 16;
        const uint64_t small_end = std::min(large_end, (small + 1) * 16);
        if (use_bounds && top->full() &&
            Bound(q, data.lo16 + small * stride, data.hi16 + small * stride, stride) >
                top->threshold()) {
          r = small_end;
          continue;
        }
        float threshold = top->threshold();
        for (; r < small_end; ++r) {
          float cost = Cost(q, data.rows + r * stride, stride);
          ++counters->evaluated;
          if (cost <= threshold) {
            top->Offer(cost, r, piece.segment);
            threshold = top->threshold();
          }
        }
      }
    }
  }
}

void BuildBounds(const float* rows, uint64_t row_count, uint32_t stride, uint32_t block,
                 std::vector<float>* lo, std::vector<float>* hi) {
  const uint64_t blocks = (row_count + block - 1) / block;
  lo->assign(blocks * stride, std::numeric_limits<float>::infinity());
  hi->assign(blocks * stride, -std::numeric_limits<float>::infinity());
  for (uint64_t r = 0; r < row_count; ++r) {
    float* l = lo->data() + (r / block) * stride;
    float* h = hi->data() + (r / block) * stride;
    const float* x = rows + r * stride;
    for (uint32_t d = 0; d < stride; ++d) {
      l[d] = std::min(l[d], x[d]);
      h[d] = std::max(h[d], x[d]);
    }
  }
}

}  // namespace mocapdb::internal
