#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "search/pose_block_tree_internal.h"
#include "search/pose_kernels_internal.h"

namespace mocapdb::internal {
namespace {

using pose_kernels::Bound;
using pose_kernels::Cost;

constexpr uint64_t kFanout = BlockTree::kFanout;
constexpr uint64_t kLeafRows = BlockTree::kLeafRows;

// The direction along which the centres of `blocks` vary most, estimated by
// power iteration on at most kSample of them (evenly spaced), started from
// the axis of largest variance.
constexpr size_t kSample = 1024;
constexpr int kIterations = 8;

std::vector<double> PrincipalDirection(std::span<const uint32_t> blocks,
                                       const std::vector<float>& centres, uint32_t dims,
                                       std::vector<double>* mean) {
  const size_t step = std::max<size_t>(1, blocks.size() / kSample);
  std::vector<const float*> sample;
  for (size_t i = 0; i < blocks.size(); i += step) {
    sample.push_back(centres.data() + size_t{blocks[i]} * dims);
  }
  mean->assign(dims, 0.0);
  for (const float* c : sample) {
    for (uint32_t d = 0; d < dims; ++d) (*mean)[d] += c[d];
  }
  for (double& m : *mean) m /= static_cast<double>(sample.size());
  std::vector<double> variance(dims, 0.0);
  for (const float* c : sample) {
    for (uint32_t d = 0; d < dims; ++d) variance[d] += (c[d] - (*mean)[d]) * (c[d] - (*mean)[d]);
  }
  std::vector<double> direction(dims, 0.0);
  direction[std::max_element(variance.begin(), variance.end()) - variance.begin()] = 1.0;
  std::vector<double> next(dims);
  for (int iteration = 0; iteration < kIterations; ++iteration) {
    std::fill(next.begin(), next.end(), 0.0);
    for (const float* c : sample) {
      double along = 0.0;
      for (uint32_t d = 0; d < dims; ++d) along += (c[d] - (*mean)[d]) * direction[d];
      for (uint32_t d = 0; d < dims; ++d) next[d] += along * (c[d] - (*mean)[d]);
    }
    double norm = 0.0;
    for (double x : next) norm += x * x;
    if (!(norm > 0.0)) break;  // all sampled centres equal: keep the axis
    norm = std::sqrt(norm);
    for (uint32_t d = 0; d < dims; ++d) direction[d] = next[d] / norm;
  }
  return direction;
}

// Orders `blocks` (a range of leaf_order) so that every aligned run of
// kFanout^j blocks is a subtree of median splits: the range is cut across the
// direction its blocks' centres vary most along (so that a node's blocks lie
// close together in every dimension, not only in the few a split by axis
// would have cut), the first part's size rounded up to a multiple of the
// largest power of the fanout below the range's size, so that the nodes
// formed later from consecutive blocks do not straddle a cut. `keyed` is
// scratch space.
void OrderBlocks(std::span<uint32_t> blocks, const std::vector<float>& centres, uint32_t dims,
                 std::vector<std::pair<double, uint32_t>>* keyed) {
  const uint64_t n = blocks.size();
  if (n <= kFanout) return;
  uint64_t unit = kFanout;
  while (unit * kFanout < n) unit *= kFanout;
  const uint64_t first = (n / 2 + unit - 1) / unit * unit;
  std::vector<double> mean;
  const std::vector<double> direction = PrincipalDirection(blocks, centres, dims, &mean);
  keyed->clear();
  for (uint32_t b : blocks) {
    const float* c = centres.data() + size_t{b} * dims;
    double along = 0.0;
    for (uint32_t d = 0; d < dims; ++d) along += (c[d] - mean[d]) * direction[d];
    keyed->push_back({along, b});
  }
  std::nth_element(keyed->begin(), keyed->begin() + first, keyed->end());
  for (uint64_t i = 0; i < n; ++i) blocks[i] = (*keyed)[i].second;
  OrderBlocks(blocks.first(first), centres, dims, keyed);
  OrderBlocks(blocks.subspan(first), centres, dims, keyed);
}

// The nodes over `children` children, each node's box the union of its
// kFanout children's boxes (child c's at child_lo(c)/child_hi(c)).
template <class ChildLo, class ChildHi>
BlockTree::Level UnionLevel(uint64_t children, uint32_t stride, ChildLo child_lo,
                            ChildHi child_hi) {
  BlockTree::Level level;
  level.count = (children + kFanout - 1) / kFanout;
  IndexFloats level_lo(level.count * stride, std::numeric_limits<float>::infinity());
  IndexFloats level_hi(level.count * stride, -std::numeric_limits<float>::infinity());
  for (uint64_t c = 0; c < children; ++c) {
    float* lo = level_lo.data() + (c / kFanout) * stride;
    float* hi = level_hi.data() + (c / kFanout) * stride;
    const float* l = child_lo(c);
    const float* h = child_hi(c);
    for (uint32_t d = 0; d < stride; ++d) {
      lo[d] = std::min(lo[d], l[d]);
      hi[d] = std::max(hi[d], h[d]);
    }
  }
  level.lo = IndexArray<float>(std::move(level_lo));
  level.hi = IndexArray<float>(std::move(level_hi));
  return level;
}

// A node waiting to be opened: node `index` of levels[depth - 1].
struct Pending {
  float bound = 0.0f;
  uint32_t depth = 1;
  uint64_t index = 0;
};

struct LeastBoundFirst {
  bool operator()(const Pending& a, const Pending& b) const { return a.bound > b.bound; }
};

// Asks for the rows of block `block` ahead of their use: the scan of a leaf
// waits on memory, not on arithmetic.
[[gnu::always_inline]] inline void PrefetchRows(const ScanData& data, uint64_t block) {
  const char* at = reinterpret_cast<const char*>(data.rows + block * kLeafRows * data.stride);
  const uint64_t rows = std::min<uint64_t>(kLeafRows, data.row_count - block * kLeafRows);
  for (uint64_t offset = 0; offset < rows * data.stride * sizeof(float); offset += 64) {
    __builtin_prefetch(at + offset);
  }
}

// Asks for the boxes of the leaves of levels[0]'s node `node`.
[[gnu::always_inline]] inline void PrefetchLeafBoxes(const BlockTree& tree, uint64_t node) {
  const uint64_t first = node * kFanout * tree.stride;
  const uint64_t floats = std::min<uint64_t>(kFanout * tree.stride, tree.leaf_lo.size() - first);
  const char* lo = reinterpret_cast<const char*>(tree.leaf_lo.data() + first);
  const char* hi = reinterpret_cast<const char*>(tree.leaf_hi.data() + first);
  for (uint64_t offset = 0; offset < floats * sizeof(float); offset += 64) {
    __builtin_prefetch(lo + offset);
    __builtin_prefetch(hi + offset);
  }
}

// The candidate rows of block `block`: its rows inside `runs`.
[[gnu::always_inline]] inline void ScanLeaf(const ScanData& data, const float* q, uint64_t block,
                                            std::span<const RowPiece> runs, TopK* top,
                                            ScanCounters* counters) {
  const uint64_t begin = block * kLeafRows;
  const uint64_t end = std::min(data.row_count, begin + kLeafRows);
  auto run = std::upper_bound(runs.begin(), runs.end(), begin,
                              [](uint64_t row, const RowPiece& p) { return row < p.end; });
  float threshold = top->threshold();
  for (; run != runs.end() && run->begin < end; ++run) {
    const uint64_t to = std::min(end, run->end);
    for (uint64_t r = std::max(begin, run->begin); r < to; ++r) {
      const float cost = Cost(q, data.rows + r * data.stride, data.stride);
      ++counters->evaluated;
      if (cost <= threshold) {
        top->Offer(cost, r, -1);
        threshold = top->threshold();
      }
    }
  }
}

// The leaves of levels[0]'s node `node`: their bounds, then those not above
// the threshold scanned best bound first (the next one's rows prefetched).
[[gnu::always_inline]] inline void ScanLeavesOf(const ScanData& data, const BlockTree& tree,
                                                const float* q, uint64_t node,
                                                std::span<const RowPiece> runs, TopK* top,
                                                ScanCounters* counters) {
  const uint64_t first = node * kFanout;
  const uint64_t count = std::min<uint64_t>(kFanout, tree.leaf_order.size() - first);
  float bounds[kFanout];
  uint32_t order[kFanout];
  uint32_t kept = 0;
  for (uint32_t i = 0; i < count; ++i) {
    const uint64_t slot = first + i;
    const float bound =
        Bound(q, data.lo16 + slot * data.stride, data.hi16 + slot * data.stride, data.stride);
    if (top->full() && bound > top->threshold()) continue;
    uint32_t at = kept++;
    for (; at > 0 && bounds[at - 1] > bound; --at) {
      bounds[at] = bounds[at - 1];
      order[at] = order[at - 1];
    }
    bounds[at] = bound;
    order[at] = i;
  }
  if (kept > 0) PrefetchRows(data, tree.leaf_order[first + order[0]]);
  for (uint32_t i = 0; i < kept; ++i) {
    if (top->full() && bounds[i] > top->threshold()) break;
    if (i + 1 < kept) PrefetchRows(data, tree.leaf_order[first + order[i + 1]]);
    ScanLeaf(data, q, tree.leaf_order[first + order[i]], runs, top, counters);
  }
}

}  // namespace

uint64_t BlockTree::bytes() const {
  uint64_t bytes = (leaf_order.size() + leaf_slot.size()) * sizeof(uint32_t) +
                   (leaf_lo.size() + leaf_hi.size()) * sizeof(float);
  for (const Level& level : levels) bytes += (level.lo.size() + level.hi.size()) * sizeof(float);
  return bytes;
}

BlockTree BuildBlockTree(const IndexFloats& lo16, const IndexFloats& hi16, uint32_t dims,
                         uint32_t stride) {
  BlockTree tree;
  tree.stride = stride;
  const uint64_t blocks = stride == 0 ? 0 : lo16.size() / stride;
  if (blocks == 0) return tree;
  std::vector<float> centres(blocks * dims);
  for (uint64_t b = 0; b < blocks; ++b) {
    for (uint32_t d = 0; d < dims; ++d) {
      centres[b * dims + d] = 0.5f * (lo16[b * stride + d] + hi16[b * stride + d]);
    }
  }
  IndexArray<uint32_t>::Owned leaf_order(blocks);
  std::iota(leaf_order.begin(), leaf_order.end(), 0u);
  std::vector<std::pair<double, uint32_t>> keyed;
  OrderBlocks(leaf_order, centres, dims, &keyed);
  IndexArray<uint32_t>::Owned leaf_slot(blocks);
  IndexFloats leaf_lo(lo16.size());
  IndexFloats leaf_hi(hi16.size());
  for (uint64_t slot = 0; slot < blocks; ++slot) {
    const uint64_t block = leaf_order[slot];
    leaf_slot[block] = static_cast<uint32_t>(slot);
    std::copy_n(lo16.begin() + block * stride, stride, leaf_lo.begin() + slot * stride);
    std::copy_n(hi16.begin() + block * stride, stride, leaf_hi.begin() + slot * stride);
  }
  tree.leaf_order = IndexArray<uint32_t>(std::move(leaf_order));
  tree.leaf_slot = IndexArray<uint32_t>(std::move(leaf_slot));
  tree.leaf_lo = IndexArray<float>(std::move(leaf_lo));
  tree.leaf_hi = IndexArray<float>(std::move(leaf_hi));
  tree.levels.push_back(UnionLevel(
      blocks, stride, [&](uint64_t c) { return tree.leaf_lo.data() + c * stride; },
      [&](uint64_t c) { return tree.leaf_hi.data() + c * stride; }));
  while (tree.levels.back().count > 1) {
    const BlockTree::Level& below = tree.levels.back();
    BlockTree::Level level = UnionLevel(
        below.count, stride, [&](uint64_t c) { return below.lo.data() + c * stride; },
        [&](uint64_t c) { return below.hi.data() + c * stride; });
    tree.levels.push_back(std::move(level));
  }
  return tree;
}

// Best-first: a heap of nodes by bound. A popped node whose bound exceeds the
// k-th best cost ends the search: every node left has a bound at least as
// large, and every row below it a cost at least its bound. Children above the
// threshold are not pushed; a node over leaves scans them when it is opened. Which rows enter the k
// best does not depend on the visiting order (TopK orders by cost, then row). Cloned for AVX2 like
// ScanPieces, with the same arithmetic (pose_kernels).
__attribute__((target_clones("avx2", "default"))) void SearchBlockTree(
    const ScanData& data, const BlockTree& tree, std::span<const float> query,
    std::span<const RowPiece> runs, std::optional<std::chrono::steady_clock::time_point> deadline,
    TopK* top, ScanCounters* counters) {
  if (tree.empty() || runs.empty()) return;
  const float* q = query.data();
  const uint32_t stride = data.stride;
  std::vector<Pending> heap;
  heap.reserve(256);
  heap.push_back({0.0f, static_cast<uint32_t>(tree.levels.size()), 0});
  for (uint64_t popped = 0; !heap.empty(); ++popped) {
    if (deadline && (popped & 15) == 0 && std::chrono::steady_clock::now() > *deadline) {
      counters->budget_exhausted = true;
      return;
    }
    std::pop_heap(heap.begin(), heap.end(), LeastBoundFirst{});
    const Pending next = heap.back();
    heap.pop_back();
    if (top->full() && next.bound > top->threshold()) return;
    // The likely next node's children boxes, while this one is worked on.
    if (!heap.empty() && heap.front().depth == 1) PrefetchLeafBoxes(tree, heap.front().index);
    const uint32_t child_depth = next.depth - 1;
    if (child_depth == 0) {
      ScanLeavesOf(data, tree, q, next.index, runs, top, counters);
      continue;
    }
    const BlockTree::Level& level = tree.levels[child_depth - 1];
    const uint64_t to = std::min(level.count, (next.index + 1) * kFanout);
    for (uint64_t c = next.index * kFanout; c < to; ++c) {
      const float bound =
          Bound(q, level.lo.data() + c * stride, level.hi.data() + c * stride, stride);
      if (top->full() && bound > top->threshold()) continue;
      heap.push_back({bound, child_depth, c});
      std::push_heap(heap.begin(), heap.end(), LeastBoundFirst{});
    }
  }
}

}  // namespace mocapdb::internal
