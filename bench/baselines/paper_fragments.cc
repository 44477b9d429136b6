#include "bench/baselines/paper_fragments.h"

#include <algorithm>
#include <charconv>
#include <cstring>

namespace mocapdb::bench {
namespace {

template <typename T>
void AppendValue(const T& value, std::vector<std::byte>* out) {
  const auto* bytes = reinterpret_cast<const std::byte*>(&value);
  out->insert(out->end(), bytes, bytes + sizeof(T));
}

void AppendNumber(uint32_t value, std::string* out) {
  char digits[16];
  auto [end, ec] = std::to_chars(digits, digits + sizeof(digits), value);
  out->append(digits, end);
}

bool HasRootPosition(const Skeleton& skeleton) {
  return !skeleton.translated_joints().empty() && skeleton.translated_joints()[0] == 0;
}

}  // namespace

FragmentExtent ExtentOf(const FragmentHeader& header, uint32_t joint_slot, uint32_t block) {
  FragmentExtent extent;
  uint32_t n = header.frame_count;
  uint32_t p = header.frames_per_block;
  auto mode = static_cast<AccessMode>(header.mode);
  bool blocked = mode == AccessMode::kByFrame || mode == AccessMode::kByJointAndFrame;
  extent.frames = blocked ? FrameRange{block * p, std::min(n, (block + 1) * p)} : FrameRange{0, n};
  bool by_joint = mode == AccessMode::kByJoint || mode == AccessMode::kByJointAndFrame;
  extent.first_joint = by_joint ? joint_slot : 0;
  extent.joint_end = by_joint ? joint_slot + 1 : header.joint_count;
  extent.root = header.has_root != 0 && extent.first_joint == 0;
  return extent;
}

void FragmentKey(std::string_view key, AccessMode mode, uint32_t joint_slot, uint32_t block,
                 std::string* out) {
  out->assign(key);
  if (mode == AccessMode::kFullAccess) return;
  if (mode == AccessMode::kByFrame) {
    out->append("#f");
    AppendNumber(block, out);
    return;
  }
  out->append("#j");
  AppendNumber(joint_slot, out);
  if (mode == AccessMode::kByJointAndFrame) {
    out->push_back('f');
    AppendNumber(block, out);
  }
}

void AppendHeaderAndBindPose(const Motion& motion, const Layout& layout,
                             std::vector<std::byte>* out) {
  size_t header_at = out->size();
  FragmentHeader header;
  header.mode = static_cast<uint8_t>(layout.mode);
  header.has_root = HasRootPosition(*motion.skeleton) ? 1 : 0;
  header.frames_per_block = layout.frames_per_block;
  header.frame_count = motion.frame_count;
  header.joint_count = uint32_t(motion.joint_count());
  header.frame_time = motion.frame_time;
  AppendValue(header, out);
  size_t bind_pose_at = out->size();
  const Skeleton& skeleton = *motion.skeleton;
  for (const Joint& joint : skeleton.joints()) {
    AppendValue(uint32_t(joint.name.size()), out);
    const auto* name = reinterpret_cast<const std::byte*>(joint.name.data());
    out->insert(out->end(), name, name + joint.name.size());
    AppendValue(joint.parent, out);
    AppendValue(joint.offset, out);
    AppendValue(uint8_t(joint.channels.size()), out);
    for (Channel channel : joint.channels) AppendValue(channel, out);
  }
  AppendValue(uint32_t(skeleton.end_sites().size()), out);
  for (const EndSite& end_site : skeleton.end_sites()) {
    AppendValue(end_site.parent, out);
    AppendValue(end_site.offset, out);
  }
  header.bind_pose_bytes = uint32_t(out->size() - bind_pose_at);
  std::memcpy(out->data() + header_at, &header, sizeof(header));
}

void AppendFragment(const Motion& motion, const FragmentExtent& extent,
                    std::vector<std::byte>* out) {
  out->reserve(out->size() + extent.bytes());
  for (uint32_t f = extent.frames.begin; f < extent.frames.end; ++f) {
    if (extent.root) AppendValue(motion.RootPosition(f), out);
    const Quat* first = &motion.rotation(f, extent.first_joint);
    const auto* bytes = reinterpret_cast<const std::byte*>(first);
    out->insert(out->end(), bytes, bytes + size_t{extent.joint_count()} * sizeof(Quat));
  }
}

Result<FragmentHeader> ParseHeader(std::span<const std::byte> entry, std::string_view key) {
  FragmentHeader header;
  if (entry.size() < sizeof(header)) {
    return Status::Corruption("entry '" + std::string(key) + "': " + std::to_string(entry.size()) +
                              " bytes, shorter than a fragment header");
  }
  std::memcpy(&header, entry.data(), sizeof(header));
  if (header.magic != kFragmentMagic || header.mode > uint8_t(AccessMode::kByJointAndFrame) ||
      sizeof(header) + size_t{header.bind_pose_bytes} > entry.size()) {
    return Status::Corruption("entry '" + std::string(key) + "': not a fragment header");
  }
  auto mode = static_cast<AccessMode>(header.mode);
  bool blocked = mode == AccessMode::kByFrame || mode == AccessMode::kByJointAndFrame;
  if (blocked && header.frames_per_block == 0) {
    return Status::Corruption("entry '" + std::string(key) + "': block size 0");
  }
  return header;
}

void DecodeFragment(std::span<const std::byte> records, const FragmentExtent& extent,
                    FrameRange frames, std::span<const uint32_t> joints, bool all_joints,
                    const PoseBuffer& out) {
  uint32_t begin = std::max(extent.frames.begin, frames.begin);
  uint32_t end = std::min(extent.frames.end, frames.end);
  if (begin >= end) return;
  size_t record_bytes = extent.record_bytes();
  const std::byte* first = records.data() + (begin - extent.frames.begin) * record_bytes;
  size_t row0 = begin - frames.begin;
  if (extent.root && !out.root_positions.empty()) {
    const std::byte* record = first;
    for (size_t row = row0; row < row0 + (end - begin); ++row, record += record_bytes) {
      std::memcpy(&out.root_positions[row], record, sizeof(Vec3));
    }
  }
  if (out.rotations.empty()) return;
  const std::byte* quats = first + (extent.root ? sizeof(Vec3) : 0);
  size_t width = joints.size();
  if (all_joints && extent.first_joint == 0 && extent.joint_end == width) {
    const std::byte* record = quats;
    for (size_t row = row0; row < row0 + (end - begin); ++row, record += record_bytes) {
      std::memcpy(&out.rotations[row * width], record, width * sizeof(Quat));
    }
    return;
  }
  for (size_t k = 0; k < width; ++k) {
    uint32_t joint = joints[k];
    if (joint < extent.first_joint || joint >= extent.joint_end) continue;
    const std::byte* record = quats + size_t{joint - extent.first_joint} * sizeof(Quat);
    for (size_t row = row0; row < row0 + (end - begin); ++row, record += record_bytes) {
      std::memcpy(&out.rotations[row * width + k], record, sizeof(Quat));
    }
  }
}

}  // namespace mocapdb::bench
