#include "bench/baselines/fragment_motion_store.h"

#include <algorithm>
#include <numeric>

#include "bench/baselines/paper_fragments.h"

namespace mocapdb::bench {
namespace {

uint32_t BlockCount(const FragmentHeader& header) {
  uint32_t p = header.frames_per_block;
  return (header.frame_count + p - 1) / p;
}

Status CheckSize(std::span<const std::byte> records, const FragmentExtent& extent,
                 std::string_view key) {
  if (records.size() != extent.bytes()) {
    return Status::Corruption("fragment '" + std::string(key) +
                              "': " + std::to_string(records.size()) + " bytes, expected " +
                              std::to_string(extent.bytes()));
  }
  return Status::Ok();
}

}  // namespace

Status FragmentMotionStore::Put(std::string_view key, const Motion& motion, const Layout& layout) {
  encode_buffer_.clear();
  AppendHeaderAndBindPose(motion, layout, &encode_buffer_);
  MOCAPDB_ASSIGN_OR_RETURN(FragmentHeader header, ParseHeader(encode_buffer_, key));
  if (layout.mode == AccessMode::kFullAccess) {
    AppendFragment(motion, ExtentOf(header, 0, 0), &encode_buffer_);
    return store_->Put(key, encode_buffer_);
  }
  MOCAPDB_RETURN_IF_ERROR(store_->Put(key, encode_buffer_));
  bool by_joint = layout.mode != AccessMode::kByFrame;
  bool blocked = layout.mode != AccessMode::kByJoint;
  uint32_t joint_slots = by_joint ? header.joint_count : 1;
  uint32_t blocks = blocked ? BlockCount(header) : 1;
  for (uint32_t joint = 0; joint < joint_slots; ++joint) {
    for (uint32_t block = 0; block < blocks; ++block) {
      encode_buffer_.clear();
      AppendFragment(motion, ExtentOf(header, joint, block), &encode_buffer_);
      FragmentKey(key, layout.mode, joint, block, &fragment_key_);
      MOCAPDB_RETURN_IF_ERROR(store_->Put(fragment_key_, encode_buffer_));
    }
  }
  return Status::Ok();
}

Status FragmentMotionStore::DecodeFrom(std::string_view key, const FragmentHeader& header,
                                       uint32_t joint_slot, uint32_t block,
                                       const GetRequest& request, std::span<const uint32_t> joints,
                                       const PoseBuffer& out) {
  FragmentKey(key, static_cast<AccessMode>(header.mode), joint_slot, block, &fragment_key_);
  MOCAPDB_ASSIGN_OR_RETURN(std::span<const std::byte> records,
                           store_->Fetch(fragment_key_, &scratch_));
  FragmentExtent extent = ExtentOf(header, joint_slot, block);
  MOCAPDB_RETURN_IF_ERROR(CheckSize(records, extent, fragment_key_));
  DecodeFragment(records, extent, request.frames, joints, request.joints.empty(), out);
  return Status::Ok();
}

Status FragmentMotionStore::Get(std::string_view key, const GetRequest& request,
                                const PoseBuffer& out) {
  MOCAPDB_ASSIGN_OR_RETURN(std::span<const std::byte> entry, store_->Fetch(key, &scratch_));
  MOCAPDB_ASSIGN_OR_RETURN(FragmentHeader header, ParseHeader(entry, key));
  MOCAPDB_RETURN_IF_ERROR(
      CheckRequest(request, out, header.frame_count, header.joint_count).status());
  std::span<const uint32_t> joints = request.joints;
  if (joints.empty()) {
    all_joints_.resize(header.joint_count);
    std::iota(all_joints_.begin(), all_joints_.end(), 0u);
    joints = all_joints_;
  }
  bool want_root = !out.root_positions.empty();
  if (want_root && header.has_root == 0) {
    std::fill_n(out.root_positions.begin(), request.frames.size(), Vec3{});
  }
  if (request.frames.size() == 0) return Status::Ok();

  auto mode = static_cast<AccessMode>(header.mode);
  if (mode == AccessMode::kFullAccess) {
    std::span<const std::byte> records = entry.subspan(sizeof(header) + header.bind_pose_bytes);
    FragmentExtent extent = ExtentOf(header, 0, 0);
    MOCAPDB_RETURN_IF_ERROR(CheckSize(records, extent, key));
    DecodeFragment(records, extent, request.frames, joints, request.joints.empty(), out);
    return Status::Ok();
  }
  uint32_t first_block = 0;
  uint32_t end_block = 1;
  if (mode != AccessMode::kByJoint) {
    first_block = request.frames.begin / header.frames_per_block;
    end_block = (request.frames.end - 1) / header.frames_per_block + 1;
  }
  if (mode == AccessMode::kByFrame) {
    for (uint32_t block = first_block; block < end_block; ++block) {
      MOCAPDB_RETURN_IF_ERROR(DecodeFrom(key, header, 0, block, request, joints, out));
    }
    return Status::Ok();
  }
  joint_wanted_.assign(header.joint_count, 0);
  if (!out.rotations.empty()) {
    for (uint32_t joint : joints) joint_wanted_[joint] = 1;
  }
  if (want_root && header.has_root != 0) joint_wanted_[0] = 1;
  for (uint32_t joint = 0; joint < header.joint_count; ++joint) {
    if (!joint_wanted_[joint]) continue;
    for (uint32_t block = first_block; block < end_block; ++block) {
      MOCAPDB_RETURN_IF_ERROR(DecodeFrom(key, header, joint, block, request, joints, out));
    }
  }
  return Status::Ok();
}

}  // namespace mocapdb::bench
