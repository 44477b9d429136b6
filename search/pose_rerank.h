// The optional second stage of pose search: re-rank the k best frames by the
// paper's DTW distance (select/dtw.h) between the last `window` frames of the
// current motion before its current frame and the first `window` frames of
// each match, so that motion matching and Algorithm 1 compose.
#pragma once

#include <cstdint>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/motion_store.h"
#include "mocapdb/pose_index.h"
#include "mocapdb/status.h"

namespace mocapdb {

struct RerankedMatch {
  PoseMatch match;
  // DTW distance over all joints (radians summed along the warping path);
  // +infinity for a match on another skeleton or with fewer than one frame after it.
  double dtw = 0.0;
};

// The matches ordered by DTW distance, then by their pose-search order.
// `current` is the motion the search continued, `frame` its current frame
// (the window is [frame - window, frame), clipped at 0).
Result<std::vector<RerankedMatch>> RerankByDtw(MotionStore* store, const MotionRef& current,
                                               uint32_t frame, uint32_t window,
                                               const std::vector<PoseMatch>& matches);

}  // namespace mocapdb
