#include "mocapdb/motion_window.h"

#include <algorithm>
#include <cstring>

namespace mocapdb {

void MotionWindow::Reset(uint32_t frames, uint32_t joints) { Resize(frames, joints, false); }

void MotionWindow::Resize(uint32_t frames, uint32_t joints, bool keep) {
  frames_ = frames;
  joints_ = joints;
  stride_ = (joints + kLanes - 1) / kLanes * kLanes;
  data_.resize(size_t{frames} * 4 * stride_);
  const uint32_t first = keep ? joints : 0;
  for (uint32_t f = 0; f < frames; ++f) {
    float* base = data_.data() + size_t{f} * 4 * stride_;
    std::fill(base + first, base + stride_, 1.0f);
    for (int c = 1; c < 4; ++c)
      std::fill(base + c * stride_ + first, base + (c + 1) * stride_, 0.0f);
  }
}

Quat MotionWindow::Get(uint32_t joint, uint32_t frame) const {
  const float* base = data_.data() + size_t{frame} * 4 * stride_ + joint;
  return Quat{base[0], base[stride_], base[2 * stride_], base[3 * stride_]};
}

void MotionWindow::Fill(const Motion& motion, FrameRange frames, const FrameMetric& metric) {
  Resize(frames.size(), static_cast<uint32_t>(metric.size()), true);
  const size_t joint_count = motion.joint_count();
  for (uint32_t i = 0; i < joints_; ++i) {
    const Quat* column = motion.rotations.data() + metric.joints()[i];
    for (uint32_t f = 0; f < frames_; ++f) Set(i, f, column[(frames.begin + f) * joint_count]);
  }
}

void MotionWindow::Fill(std::span<const RotationView> columns, FrameRange frames) {
  Resize(frames.size(), static_cast<uint32_t>(columns.size()), true);
  for (uint32_t j = 0; j < joints_; ++j) {
    const RotationView& view = columns[j];
    // Walk each contiguous run with its byte stride rather than paying the
    // block arithmetic of operator[] per frame; a constant column has stride 0.
    for (uint32_t f = 0; f < frames_;) {
      uint32_t run = std::min(view.ContiguousFrom(frames.begin + f), frames_ - f);
      const std::byte* element = reinterpret_cast<const std::byte*>(view.Pointer(frames.begin + f));
      for (uint32_t r = 0; r < run; ++r, element += view.element_stride()) {
        Quat q;
        std::memcpy(&q, element, sizeof(Quat));
        Set(j, f + r, q);
      }
      f += run;
    }
  }
}

void MotionWindow::FillJointMajor(std::span<const Quat> rotations, uint32_t frame_count,
                                  uint32_t joints) {
  Resize(frame_count, joints, true);
  for (uint32_t j = 0; j < joints; ++j) {
    for (uint32_t f = 0; f < frame_count; ++f) Set(j, f, rotations[size_t{j} * frame_count + f]);
  }
}

bool MotionWindow::AllFinite() const {
  // x - x is 0 for a finite x and NaN for NaN or infinity; summing keeps the
  // loop branch-free so that it vectorizes.
  float sum = 0.0f;
  for (float value : data_) sum += value - value;
  return sum == 0.0f;
}

}  // namespace mocapdb
