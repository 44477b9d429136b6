// A tree of boxes over the 16-row blocks of a PoseIndex, for the exact search
// over most of its rows (spec/features.md section 6.1). Rows stay in index
// order (the order ties are broken in); only the blocks are reordered, by
// median splits of their box centres along the widest dimension, so that the
// 16 children of a node lie near each other in feature space and the node's
// box, their union, is tight. A search visits nodes best bound first and
// stops at the first bound above the k-th best cost, so it is exact, and the
// number of bounds it evaluates grows with the depth (log16 of the blocks),
// not with the blocks. Internal to select/.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "search/huge_page_allocator_internal.h"
#include "search/index_array_internal.h"
#include "search/pose_scan_internal.h"

namespace mocapdb::internal {

struct BlockTree {
  static constexpr uint32_t kLeafRows = kSmallBlockRows;
  static constexpr uint32_t kFanout = 16;
  struct Level {
    uint64_t count = 0;        // nodes
    IndexArray<float> lo, hi;  // node n's box at n * stride
  };
  uint32_t stride = 0;
  // The leaves: blocks of 16 rows (block b: rows [16 b, 16 b + 16)) in tree
  // order, their boxes stored in that order so that a node's 16 are
  // contiguous; leaf_slot is the inverse of leaf_order.
  IndexArray<uint32_t> leaf_order;  // block of each slot
  IndexArray<uint32_t> leaf_slot;   // slot of each block
  IndexArray<float> leaf_lo, leaf_hi;
  // levels[0]'s node n holds the leaves in slots [16 n, 16 n + 16);
  // levels[i]'s node n holds nodes [16 n, 16 n + 16) of levels[i - 1];
  // levels.back() is the root alone.
  std::vector<Level> levels;

  bool empty() const { return leaf_order.empty(); }
  uint64_t bytes() const;
};

// Over the blocks of 16 rows whose boxes (block b's at b * stride) are lo16
// and hi16; the first `dims` floats of each box order them.
BlockTree BuildBlockTree(const IndexFloats& lo16, const IndexFloats& hi16, uint32_t dims,
                         uint32_t stride);

// The k best of the rows inside `runs` (ascending, disjoint) into `top`: the
// rows ScanPieces with bounds would give. Stops at `deadline`.
// REQUIRES: `data` is the tree's index (its lo16/hi16 are the tree's leaves).
void SearchBlockTree(const ScanData& data, const BlockTree& tree, std::span<const float> query,
                     std::span<const RowPiece> runs,
                     std::optional<std::chrono::steady_clock::time_point> deadline, TopK* top,
                     ScanCounters* counters);

}  // namespace mocapdb::internal
