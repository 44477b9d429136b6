// The candidate rows of one PoseIndex search (spec/features.md section 6): the
// rows of the segments (or of every motion), minus exclusions, end margins and
// the continuation row, as ascending disjoint pieces that remember their
// segment, and the same rows joined into runs for the scan. Built before the
// scan so that the scan's cost is proportional to the frames that pass. The
// preparation is linear in the segments: bucketed by motion unless they come
// grouped by ascending motion, then each motion's owned rows found by
// SegmentOwners (segment_owners_internal.h), O(1) per segment for a
// PhaseQuery's hits. Internal.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mocapdb/motion.h"
#include "search/pose_scan_internal.h"

namespace mocapdb::internal {

// One motion's rows in the index: frames [first_frame, first_frame + rows)
// are rows [first_row, first_row + rows).
struct IndexedMotion {
  std::string key;
  uint64_t first_row = 0;
  uint32_t first_frame = 0;
  uint32_t rows = 0;
};

struct SegmentInput {
  uint32_t motion = 0;  // index into the motions
  FrameRange frames;
  int64_t id = 0;  // reported as the pieces' segment
};

struct ExclusionInput {
  uint32_t motion = 0;
  FrameRange frames;
};

struct CandidateRows {
  // Ascending and disjoint; each belongs to one motion and one segment (-1
  // without segments). What a matched row's segment is looked up in.
  std::vector<RowPiece> pieces;
  // The pieces with adjacent ones joined (segment -1): what the scan visits,
  // so its work does not depend on how many segments cut the rows.
  std::vector<RowPiece> runs;
  uint64_t rows = 0;  // in the pieces
  // The segment of `skip_row` when it was a candidate (it is then in no piece).
  std::optional<int64_t> skipped_segment;
};

// `segments` (in priority order: a row in several belongs to the first) or,
// when null, every motion; minus `exclusions`, the last `end_margin` rows of
// each motion and `skip_row`.
CandidateRows Candidates(const std::vector<IndexedMotion>& motions,
                         const std::vector<SegmentInput>* segments,
                         const std::vector<ExclusionInput>& exclusions, uint32_t end_margin,
                         std::optional<uint64_t> skip_row);

}  // namespace mocapdb::internal
