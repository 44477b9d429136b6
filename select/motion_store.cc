#include "select/motion_store.h"

namespace mocapdb {

Result<MotionRef> DatabaseMotionStore::Find(std::string_view key) const { return db_.Find(key); }

Result<Motion> DatabaseMotionStore::Fetch(const MotionRef& motion, FrameRange frames) {
  return db_.ReadMotion(motion, frames);
}

Status DatabaseMotionStore::FillWindow(const MotionRef& motion, FrameRange frames,
                                       const FrameMetric& metric, MotionWindow* window) {
  if (motion.layout.compression == Compression::kNone) {
    views_.clear();
    for (uint32_t joint : metric.joints()) {
      MOCAPDB_ASSIGN_OR_RETURN(RotationView view, db_.Rotations(motion, joint, frames));
      views_.push_back(view);
    }
    window->Fill(views_);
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
