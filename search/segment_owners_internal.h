// Which of one motion's segments owns which of its rows (spec/features.md
// section 6: a row in several segments belongs to the first in the query's
// order). Used by the candidate rows of a pose search (pose_candidates.cc).
// Internal to select/.
#pragma once

#include <cstdint>
#include <vector>

namespace mocapdb::internal {

// Rows [begin, end) of one motion, relative to its first row, and the
// segment's position in the query's order (lower: higher priority).
struct LocalSegment {
  uint32_t begin = 0;
  uint32_t end = 0;
  uint32_t priority = 0;
};

// Reusable scratch space of SegmentOwners, so that sweeping many motions
// allocates once.
struct OwnerScratch {
  std::vector<uint64_t> heap;
  std::vector<uint64_t> owned_bits;
  std::vector<uint64_t> start_bits;
  std::vector<uint32_t> piece_owner;
  std::vector<uint32_t> piece_end;
};

// Appends to `owned`, ascending and disjoint, the rows each of `segments` (in
// priority order, non-empty, one motion's) owns, with its priority. Three
// ways, chosen by what they cost (each is exact):
// - segments that ascend by first row in priority order (a PhaseQuery's hits):
//   each owns its rows past the furthest end before it, O(1) each;
// - a bitmap over the rows the segments span, painted in priority order 64
//   rows a step: O(span / 64 + sum of lengths / 64 + pieces), chosen when that
//   is at most 8 words a segment;
// - otherwise a sort by first row and a sweep with a min-heap of the open
//   segments' (priority, end): O(n log n).
// `segments` may be reordered.
void SegmentOwners(std::vector<LocalSegment>& segments, OwnerScratch& scratch,
                   std::vector<LocalSegment>* owned);

}  // namespace mocapdb::internal
