#include "engine/motion_geometry.h"

namespace mocapdb::internal {

uint32_t BlockFramesFor(AccessMode mode, uint32_t frames_per_block, uint32_t frame_count) {
  uint32_t whole = frame_count == 0 ? 1 : frame_count;
  if (mode == AccessMode::kFullAccess || mode == AccessMode::kByJoint) return whole;
  if (frames_per_block == 0) return 1;
  return frames_per_block < whole ? frames_per_block : whole;
}

uint64_t FragmentCountFor(AccessMode mode, uint32_t joint_count, uint32_t block_count) {
  switch (mode) {
    case AccessMode::kFullAccess:
      return 1;
    case AccessMode::kByFrame:
      return block_count;
    case AccessMode::kByJoint:
      return joint_count;
    case AccessMode::kByJointAndFrame:
      return uint64_t{joint_count} * block_count;
  }
  return 0;
}

FragmentShape ShapeOfFragment(AccessMode mode, uint32_t block_frames, uint32_t joint,
                              bool joint_varying, uint32_t varying_quats, uint32_t varying_vecs) {
  FragmentShape shape;
  shape.frames = block_frames;
  if (JointFragments(mode)) {
    shape.quat_chunks = joint_varying ? 1 : 0;
    shape.vec_chunks = joint == 0 ? varying_vecs : 0;
  } else {
    shape.quat_chunks = varying_quats;
    shape.vec_chunks = varying_vecs;
  }
  return shape;
}

MotionPlan PlanMotion(const Layout& layout, uint32_t frame_count, uint32_t joint_count,
                      const std::vector<bool>& constant) {
  MotionPlan plan;
  plan.block_frames = BlockFramesFor(layout.mode, layout.frames_per_block, frame_count);
  plan.block_count = BlockCountFor(frame_count, plan.block_frames);
  plan.fragment_count = FragmentCountFor(layout.mode, joint_count, plan.block_count);
  plan.columns.resize(constant.size());
  uint32_t quat_constants = 0;
  uint32_t vec_constants = 0;
  uint32_t ordinal = 0;
  for (size_t c = 0; c < constant.size(); ++c) {
    ColumnPlan& column = plan.columns[c];
    bool rotation = c < joint_count;
    if (constant[c]) {
      column.constant = true;
      column.ordinal = rotation ? quat_constants++ : vec_constants++;
      continue;
    }
    column.ordinal = ordinal++;
    (rotation ? plan.varying_quats : plan.varying_vecs)++;
  }
  uint64_t sq = QuatChunkBytes(plan.block_frames);
  uint64_t sv = VecChunkBytes(plan.block_frames);
  uint64_t blocks = plan.block_count;
  if (!JointFragments(layout.mode)) {
    // Every fragment: varying rotations in joint order, then varying translations.
    uint64_t stride = plan.varying_quats * sq + plan.varying_vecs * sv;
    uint64_t at = 0;
    for (size_t c = 0; c < constant.size(); ++c) {
      if (constant[c]) continue;
      ColumnPlan& column = plan.columns[c];
      column.offset_in_fragment = at;
      column.data_offset = at;
      column.block_stride = stride;
      at += c < joint_count ? sq : sv;
    }
    plan.data_length = blocks * stride;
    return plan;
  }
  // One group of B fragments per joint; joint 0's fragments carry the translations.
  uint64_t group_start = 0;
  for (uint32_t joint = 0; joint < joint_count; ++joint) {
    uint64_t fragment = constant[joint] ? 0 : sq;
    if (joint == 0) fragment += plan.varying_vecs * sv;
    if (fragment == 0) continue;
    uint64_t at = 0;
    auto place = [&](size_t c, uint64_t size) {
      ColumnPlan& column = plan.columns[c];
      column.offset_in_fragment = at;
      column.data_offset = group_start + at;
      column.block_stride = fragment;
      at += size;
    };
    if (!constant[joint]) place(joint, sq);
    if (joint == 0) {
      for (size_t c = joint_count; c < constant.size(); ++c) {
        if (!constant[c]) place(c, sv);
      }
    }
    group_start += blocks * fragment;
  }
  plan.data_length = group_start;
  return plan;
}

}  // namespace mocapdb::internal
