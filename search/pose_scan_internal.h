// The scan of PoseIndex (spec/features.md section 6): weighted squared distance
// of a normalised query to index rows, block bounds over 16 and 64 rows, and
// the k best in (cost, row) order. Rows are `stride` floats (the dimensions
// rounded up to 8, padded with zeros), so the cost is eight lanes of partial
// sums reduced in a fixed order: the bounded scan and the brute force give the
// same bits. Internal to select/.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "mocapdb/pose_index.h"
#include "search/huge_page_allocator_internal.h"

namespace mocapdb::internal {

// The rows of the index's two block sizes (their bounding boxes: lo16/hi16, lo64/hi64).
inline constexpr uint64_t kSmallBlockRows = PoseIndex::kSmallBlock;
inline constexpr uint64_t kLargeBlockRows = PoseIndex::kLargeBlock;

// Rows [begin, end) of the index to scan, all belonging to one motion and one
// segment (or none: -1).
struct RowPiece {
  uint64_t begin = 0;
  uint64_t end = 0;
  int64_t segment = -1;
};

struct ScoredRow {
  float cost = 0.0f;
  uint64_t row = 0;
  int64_t segment = -1;
};

// The k least (cost, row) seen so far: a heap with the worst on top, so that
// an offer costs O(log k) whatever k is (a k beyond the candidates, e.g. "all
// of them in order", must not make the search quadratic), and memory grows
// with the rows kept, not with k.
class TopK {
 public:
  explicit TopK(size_t k) : k_(k) { best_.reserve(std::min<size_t>(k, 1024)); }
  bool full() const { return best_.size() == k_; }
  size_t capacity() const { return k_; }
  // The cost a row must not exceed to enter (infinity while not full).
  float threshold() const;
  void Offer(float cost, uint64_t row, int64_t segment);
  // The rows kept, ascending by (cost, row); leaves the TopK empty.
  std::vector<ScoredRow> TakeSorted();

 private:
  size_t k_;
  std::vector<ScoredRow> best_;  // a max-heap by (cost, row)
};

struct BlockTree;

struct ScanData {
  uint32_t stride = 0;          // floats per row, a multiple of 8
  const float* rows = nullptr;  // row r at rows + r * stride
  uint64_t row_count = 0;
  // The box of block b (rows [16b, 16b + 16)) at lo16 + slot16[b] * stride
  // (the block tree's order).
  const float* lo16 = nullptr;
  const float* hi16 = nullptr;
  const uint32_t* slot16 = nullptr;
  const float* lo64 = nullptr;
  const float* hi64 = nullptr;
  // The tree over the 16-row blocks (pose_block_tree_internal.h).
  const BlockTree* tree = nullptr;
};

struct ScanCounters {
  uint64_t evaluated = 0;
  bool budget_exhausted = false;
};

float RowCost(const float* query, const float* row, uint32_t stride);

// Scans `pieces` (ascending, disjoint) into `top`. With `use_bounds`, skips
// blocks whose bound exceeds the current threshold, and searches the block
// tree instead when the pieces hold at least 1/kTreeShare of the rows. The
// tree's nodes know nothing of the candidates, so it opens nodes near the
// query whose rows a filter left out: with 13% of 1M rows passing it measured
// 319 us against the block scan's 277 us, with all of them 60 against 315 us.
// Stops at `deadline`.
constexpr uint64_t kTreeShare = 2;

void ScanPieces(const ScanData& data, std::span<const float> query,
                std::span<const RowPiece> pieces, bool use_bounds,
                std::optional<std::chrono::steady_clock::time_point> deadline, TopK* top,
                ScanCounters* counters);

// Per-dimension minimum and maximum of each block of `block` rows.
void BuildBounds(const float* rows, uint64_t row_count, uint32_t stride, uint32_t block,
                 IndexFloats* lo, IndexFloats* hi);

}  // namespace mocapdb::internal
