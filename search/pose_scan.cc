#include <algorithm>
#include <limits>

#include "search/pose_block_tree_internal.h"
#include "search/pose_kernels_internal.h"
#include "search/pose_scan_internal.h"

namespace mocapdb::internal {
namespace {

using pose_kernels::Bound;
using pose_kernels::Cost;

// (cost, row) order: the order of the k best.
bool Before(const ScoredRow& a, const ScoredRow& b) {
  return a.cost < b.cost || (a.cost == b.cost && a.row < b.row);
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
  return full() ? best_.front().cost : std::numeric_limits<float>::infinity();
}

void TopK::Offer(float cost, uint64_t row, int64_t segment) {
  const ScoredRow offered{cost, row, segment};
  if (full()) {
    if (!Before(offered, best_.front())) return;
    std::pop_heap(best_.begin(), best_.end(), Before);
    best_.back() = offered;
  } else {
    best_.push_back(offered);
  }
  std::push_heap(best_.begin(), best_.end(), Before);
}

std::vector<ScoredRow> TopK::TakeSorted() {
  std::sort_heap(best_.begin(), best_.end(), Before);
  return std::move(best_);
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
    const uint64_t small = r / kSmallBlockRows;
    const uint64_t small_end = std::min(task.end, (small + 1) * kSmallBlockRows);
    if (use_bounds && top->full() &&
        Bound(q, data.lo16 + uint64_t{data.slot16[small]} * stride,
              data.hi16 + uint64_t{data.slot16[small]} * stride, stride) > top->threshold()) {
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
// With bounds, every large block's bound is computed first; the few blocks of
// least bound are scanned first (a partial selection, not a heap of all), so
// the threshold falls fast; then only the blocks whose bound does not exceed
// it are kept, sorted and visited best first until a bound exceeds the
// threshold. Which rows enter the k best does not depend on the order (TopK
// orders by cost, then row), and a skipped block's bound exceeds a threshold
// that only falls, so the result is exact.
__attribute__((target_clones("avx2", "default"))) void ScanPieces(
    const ScanData& data, std::span<const float> query, std::span<const RowPiece> pieces,
    bool use_bounds, std::optional<std::chrono::steady_clock::time_point> deadline, TopK* top,
    ScanCounters* counters) {
  if (use_bounds && !data.tree->empty()) {
    uint64_t candidates = 0;
    for (const RowPiece& piece : pieces) candidates += piece.end - piece.begin;
    if (candidates * kTreeShare >= data.row_count) {
      SearchBlockTree(data, *data.tree, query, pieces, deadline, top, counters);
      return;
    }
  }
  const float* q = query.data();
  const uint32_t stride = data.stride;
  std::vector<BlockTask> tasks;
  for (const RowPiece& piece : pieces) {
    for (uint64_t r = piece.begin; r < piece.end;) {
      const uint64_t large = r / kLargeBlockRows;
      const uint64_t end = std::min(piece.end, (large + 1) * kLargeBlockRows);
      float bound = use_bounds
                        ? Bound(q, data.lo64 + large * stride, data.hi64 + large * stride, stride)
                        : 0.0f;
      tasks.push_back({bound, r, end, piece.segment});
      r = end;
    }
  }
  size_t done = 0;
  // Visits tasks [from, to) in order; false when the scan must stop (the
  // deadline passed, or, with `sorted`, a bound above the threshold: every
  // later one is larger).
  auto visit = [&](size_t from, size_t to, bool sorted) {
    for (size_t i = from; i < to; ++i, ++done) {
      if (deadline && (done & 15) == 0 && std::chrono::steady_clock::now() > *deadline) {
        counters->budget_exhausted = true;
        return false;
      }
      if (sorted && top->full() && tasks[i].bound > top->threshold()) return false;
      ScanTask(data, q, tasks[i], use_bounds, top, counters);
    }
    return true;
  };
  if (!use_bounds) {
    visit(0, tasks.size(), false);
    return;
  }
  auto by_bound = [](const BlockTask& a, const BlockTask& b) { return a.bound < b.bound; };
  // Enough blocks to hold k rows twice over, and at least 16.
  const size_t seed =
      std::min(tasks.size(), std::max<size_t>(16, 2 * (top->capacity() / kLargeBlockRows + 1)));
  std::nth_element(tasks.begin(), tasks.begin() + seed, tasks.end(), by_bound);
  std::sort(tasks.begin(), tasks.begin() + seed, by_bound);
  // Every task after the seed has a bound >= the seed's largest.
  if (!visit(0, seed, true)) return;
  auto rest = tasks.begin() + seed;
  if (top->full()) {
    const float threshold = top->threshold();
    rest = std::partition(rest, tasks.end(),
                          [threshold](const BlockTask& t) { return t.bound <= threshold; });
    std::sort(tasks.begin() + seed, rest, by_bound);
    visit(seed, rest - tasks.begin(), true);
    return;
  }
  // Fewer than k rows so far: every other block, best first.
  std::sort(rest, tasks.end(), by_bound);
  visit(seed, tasks.size(), true);
}

void BuildBounds(const float* rows, uint64_t row_count, uint32_t stride, uint32_t block,
                 IndexFloats* lo, IndexFloats* hi) {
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
