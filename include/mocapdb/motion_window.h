// MotionWindow: a short run of frames of some joints, the input of the DTW
// kernel, in the layout the kernel wants: frame by frame, each quaternion
// component as its own float array over the joints (structure of arrays), the
// joint count padded to a multiple of kLanes with identity rotations so that
// the kernel's loop over joints runs whole vectors. (Vectorising over joints
// rather than frames wastes 2 lanes of 40 on a 38-joint skeleton where padding
// 10 frames to 16 would waste 6.)
//
// A window is a small reusable scratch buffer (10 frames x 38 joints is 6 KB),
// not a copy of a motion: it is filled from zero-copy views of the database
// (Fill from RotationViews), from a Get buffer, or from an in-memory Motion.
// Filling reuses the capacity: after the first window of a given size nothing
// is allocated. Not thread-safe; one per thread.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "mocapdb/frame_distance.h"
#include "mocapdb/motion.h"
#include "mocapdb/motion_view.h"
#include "mocapdb/quaternion.h"

namespace mocapdb {

class MotionWindow {
 public:
  static constexpr uint32_t kLanes = 8;

  // Makes room for `frames` frames of `joints` joints, all identity.
  void Reset(uint32_t frames, uint32_t joints);

  uint32_t frames() const { return frames_; }
  uint32_t joints() const { return joints_; }
  // Floats in one component array: joints() rounded up to kLanes.
  uint32_t stride() const { return stride_; }

  // Component c (0 w, 1 x, 2 y, 3 z) of frame f over the joints, stride() floats;
  // the four arrays of a frame follow each other.
  const float* frame(uint32_t f) const { return data_.data() + size_t{f} * 4 * stride_; }
  Quat Get(uint32_t joint, uint32_t frame) const;
  // REQUIRES: joint < joints(), frame < frames().
  void Set(uint32_t joint, uint32_t frame, const Quat& q) {
    float* base = data_.data() + size_t{frame} * 4 * stride_ + joint;
    base[0] = q.w;
    base[stride_] = q.x;
    base[2 * stride_] = q.y;
    base[3 * stride_] = q.z;
  }

  // Frames `frames` of the metric's joints of a frame-major motion, in metric
  // order. REQUIRES: frames.end <= motion.frame_count and the motion has at
  // least metric.min_joint_count() joints.
  void Fill(const Motion& motion, FrameRange frames, const FrameMetric& metric);
  // Frames `frames` (indices into the views) of one view per window joint.
  // REQUIRES: frames.end <= every view's size().
  void Fill(std::span<const RotationView> columns, FrameRange frames);
  // A joint-major buffer: rotations[j * frame_count + f] for `joints` joints.
  void FillJointMajor(std::span<const Quat> rotations, uint32_t frame_count, uint32_t joints);

  // Whether every component is finite. Views read unverified bytes, so a
  // damaged chunk can hold NaN or infinity; DTW's minima would step around
  // such a cell (a NaN never compares less) and still return a finite
  // distance, so the selector asks this before trusting a window.
  bool AllFinite() const;

 private:
  // Sets the shape; the padding joints [joints, stride) become identity and,
  // unless `keep`, so do the real ones (which the caller then overwrites).
  void Resize(uint32_t frames, uint32_t joints, bool keep);

  std::vector<float> data_;
  uint32_t frames_ = 0;
  uint32_t joints_ = 0;
  uint32_t stride_ = 0;
};

}  // namespace mocapdb
