#include "mocapdb/motion_store.h"

#include <algorithm>

namespace mocapdb {

Result<MotionRef> DatabaseMotionStore::Find(std::string_view key) const { return db_.Find(key); }

Result<Motion> DatabaseMotionStore::Fetch(const MotionRef& motion, FrameRange frames) {
  return db_.ReadMotion(motion, frames);
}

Result<const DatabaseMotionStore::Columns*> DatabaseMotionStore::ColumnsOf(
    const MotionRef& motion, const FrameMetric& metric) {
  auto it = columns_.find(std::string(motion.key()));
  if (it != columns_.end()) {
    const Columns& cached = it->second;
    if (cached.motion.SameEntry(motion) && std::ranges::equal(cached.joints, metric.joints())) {
      return &cached;
    }
  }
  Columns columns;
  columns.motion = motion;
  columns.joints.assign(metric.joints().begin(), metric.joints().end());
  for (uint32_t joint : metric.joints()) {
    MOCAPDB_ASSIGN_OR_RETURN(RotationView view,
                             db_.Rotations(motion, joint, FrameRange{0, motion.frame_count()}));
    columns.views.push_back(view);
  }
  if (columns_.size() >= kCachedMotions) columns_.clear();
  Columns& stored = columns_[std::string(motion.key())];
  stored = std::move(columns);
  return &stored;
}

Status DatabaseMotionStore::FillWindow(const MotionRef& motion, FrameRange frames,
                                       const FrameMetric& metric, MotionWindow* window) {
  if (motion.layout().compression == Compression::kNone) {
    MOCAPDB_ASSIGN_OR_RETURN(const Columns* columns, ColumnsOf(motion, metric));
    window->Fill(columns->views, frames);
    ++viewed_windows_;
    return Status::Ok();
  }
  buffer_.resize(size_t{frames.size()} * metric.size());
  GetRequest request;
  request.frames = frames;
  request.joints = metric.joints();
  request.order = PoseOrder::kJointMajor;
  PoseBuffer out;
  out.rotations = buffer_;
  MOCAPDB_RETURN_IF_ERROR(db_.Get(motion, request, out));
  window->FillJointMajor(buffer_, frames.size(), static_cast<uint32_t>(metric.size()));
  ++copied_windows_;
  return Status::Ok();
}

}  // namespace mocapdb
