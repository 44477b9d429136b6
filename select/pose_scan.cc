#include <algorithm>
#include <limits>

#include "select/pose_scan_internal.h"

namespace mocapdb::internal {
namespace {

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
// rounding is monotone, so the bound never exceeds a row's cost.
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

// A piece of rows inside one large block, with that block's bound.
struct BlockTask {
  float bound = 0.0f;
  uint64_t begin = 0;
  uint64_t end = 0;
  int64_t segment = -1;
};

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

// Rows of one large block: small-block bounds, then the rows' costs.
[[gnu::always_inline]] inline void ScanTask(const ScanData& data, const float* q,
                                            const BlockTask& task, bool use_bounds, TopK* top,
                                            ScanCounters* counters) {
  const uint32_t stride = data.stride;
  uint64_t r = task.begin;
  while (r < task.end) {
    const uint64_t small = r / 16;
    const uint64_t small_end = std::min(task.end, (small + 1) * 16);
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
        top->Offer(cost, r, task.segment);
        threshold = top->threshold();
      }
    }
  }
}

// Cloned for AVX2 (chosen at load time); the arithmetic is the same IEEE
// operations in the same order in both clones (no FMA: -ffp-contract=off).
// With bounds, every large block's bound is computed first and the blocks are
// visited best first, so the threshold falls fast and the scan stops at the
// first block whose bound exceeds it; which rows enter the k best does not
// depend on the order (TopK orders by cost, then row).
__attribute__((target_clones("avx2", "default"))) void ScanPieces(
    const ScanData& data, std::span<const float> query, std::span<const RowPiece> pieces,
    bool use_bounds, std::optional<std::chrono::steady_clock::time_point> deadline, TopK* top,
    ScanCounters* counters) {
  const float* q = query.data();
  const uint32_t stride = data.stride;
  std::vector<BlockTask> tasks;
  for (const RowPiece& piece : pieces) {
    for (uint64_t r = piece.begin; r < piece.end;) {
      const uint64_t large = r / 64;
      const uint64_t end = std::min(piece.end, (large + 1) * 64);
      float bound = use_bounds
                        ? Bound(q, data.lo64 + large * stride, data.hi64 + large * stride, stride)
                        : 0.0f;
      tasks.push_back({bound, r, end, piece.segment});
      r = end;
    }
  }
  auto later = [](const BlockTask& a, const BlockTask& b) { return a.bound > b.bound; };
  if (use_bounds) std::make_heap(tasks.begin(), tasks.end(), later);
  for (size_t done = 0; done < tasks.size(); ++done) {
    if (deadline && (done & 15) == 0 && std::chrono::steady_clock::now() > *deadline) {
      counters->budget_exhausted = true;
      return;
    }
    BlockTask task = tasks[done];
    if (use_bounds) {
      std::pop_heap(tasks.begin(), tasks.end() - done, later);
      task = tasks[tasks.size() - done - 1];
      if (top->full() && task.bound > top->threshold()) return;  // every later bound is larger
    }
    ScanTask(data, q, task, use_bounds, top, counters);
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
