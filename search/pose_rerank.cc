#include "search/pose_rerank.h"

#include <algorithm>
#include <limits>

#include "mocapdb/dtw.h"
#include "mocapdb/frame_distance.h"
#include "mocapdb/motion_window.h"

namespace mocapdb {

Result<std::vector<RerankedMatch>> RerankByDtw(MotionStore* store, const MotionRef& current,
                                               uint32_t frame, uint32_t window,
                                               const std::vector<PoseMatch>& matches) {
  if (window == 0) return Status::InvalidArgument("rerank: the DTW window must be at least 1");
  const FrameMetric metric = FrameMetric::AllJoints(current.joint_count());
  MotionWindow query;
  const uint32_t end = std::min(frame, current.frame_count());
  const FrameRange before{end > window ? end - window : 0, end};
  if (before.size() == 0) {
    return Status::InvalidArgument("rerank: no frames before frame " + std::to_string(frame) +
                                   " of '" + std::string(current.key()) + "' to compare");
  }
  MOCAPDB_RETURN_IF_ERROR(store->FillWindow(current, before, metric, &query));
  DtwComputer dtw;
  MotionWindow candidate;
  std::vector<RerankedMatch> out;
  for (const PoseMatch& match : matches) {
    RerankedMatch r{match, std::numeric_limits<double>::infinity()};
    MOCAPDB_ASSIGN_OR_RETURN(MotionRef ref, store->Find(match.key));
    if (ref.skeleton_id() == current.skeleton_id() && match.frame < ref.frame_count()) {
      FrameRange after{match.frame, std::min(ref.frame_count(), match.frame + window)};
      MOCAPDB_RETURN_IF_ERROR(store->FillWindow(ref, after, metric, &candidate));
      r.dtw = dtw.Run(query, candidate, metric.weights()).distance;
    }
    out.push_back(r);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const RerankedMatch& a, const RerankedMatch& b) { return a.dtw < b.dtw; });
  return out;
}

}  // namespace mocapdb
