// The candidate rows of one PoseIndex search (spec/features.md section 6): the
// rows of the segments (or of every motion), minus exclusions, end margins and
// the continuation row, as ascending disjoint pieces. Built before the scan so
// that the scan's cost is proportional to the frames that pass. Internal.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/motion.h"
#include "select/pose_scan_internal.h"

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
  size_t motion = 0;  // index into the motions
  FrameRange frames;
  int64_t id = 0;  // reported as the pieces' segment
};

struct ExclusionInput {
  size_t motion = 0;
  FrameRange frames;
};

// `segments` (in priority order; a frame in several belongs to the first) or,
// when absent, every motion; minus `exclusions`, the last `end_margin` rows of
// each motion and `skip_row`.
std::vector<RowPiece> CandidatePieces(const std::vector<IndexedMotion>& motions,
                                      const std::optional<std::vector<SegmentInput>>& segments,
                                      const std::vector<ExclusionInput>& exclusions,
                                      uint32_t end_margin, std::optional<uint64_t> skip_row);

}  // namespace mocapdb::internal
