#include "engine/read_plan.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>

#include "engine/row_scatter.h"

namespace mocapdb::internal {
namespace ff = file_format;

Status VerifyHeaderRegion(const MotionAccess& motion) {
  if (Checksum64(motion.extent, motion.entry.table_offset, ChecksumSeed::kHeader) !=
      motion.entry.header_checksum) {
    return Status::Corruption(motion.Where(motion.entry.extent_offset, "header") +
                              "checksum mismatch");
  }
  return Status::Ok();
}

ReadScratch& ThreadReadScratch() {
  thread_local ReadScratch scratch;
  return scratch;
}

void PoisonOutput(const PoseBuffer& out) {
  constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
  std::fill(out.rotations.begin(), out.rotations.end(), Quat{kNan, kNan, kNan, kNan});
  std::fill(out.root_positions.begin(), out.root_positions.end(), Vec3{kNan, kNan, kNan});
  std::fill(out.translations.begin(), out.translations.end(), Vec3{kNan, kNan, kNan});
}

Status CheckRead(const MotionAccess& motion, const GetRequest& request, const PoseBuffer& out) {
  const ff::MotionEntry& e = motion.entry;
  auto what = [&] { return *motion.path + ": motion '" + std::string(motion.key) + "': "; };
  if (request.frames.begin > request.frames.end || request.frames.end > e.frame_count) {
    return Status::InvalidArgument(what() + "frames " + std::to_string(request.frames.begin) + ":" +
                                   std::to_string(request.frames.end) + " outside its " +
                                   std::to_string(e.frame_count) + " frames");
  }
  for (uint32_t joint : request.joints) {
    if (joint >= e.joint_count) {
      return Status::InvalidArgument(what() + "joint " + std::to_string(joint) + " of " +
                                     std::to_string(e.joint_count));
    }
  }
  size_t frames = request.frames.size();
  size_t joints = request.joints.empty() ? e.joint_count : request.joints.size();
  if ((!out.rotations.empty() && out.rotations.size() != frames * joints) ||
      (!out.root_positions.empty() && out.root_positions.size() != frames) ||
      (!out.translations.empty() && out.translations.size() != frames * e.translated_count)) {
    return Status::InvalidArgument(what() + "an output buffer has the wrong size (rotations " +
                                   std::to_string(frames * joints) + ", root positions " +
                                   std::to_string(frames) + ", translations " +
                                   std::to_string(frames * e.translated_count) + " wanted)");
  }
  return Status::Ok();
}

Status PlanRead(const MotionAccess& motion, const GetRequest& request, const PoseBuffer& out,
                ReadPlan* plan) {
  const ff::MotionEntry& e = motion.entry;
  const uint32_t frames = request.frames.size();
  plan->frames = request.frames;
  plan->verify = request.verify_checksums;
  plan->columns.clear();
  if (plan->verify) MOCAPDB_RETURN_IF_ERROR(VerifyHeaderRegion(motion));
  auto add = [&](uint32_t column, std::byte* destination, size_t stride) -> Status {
    MOCAPDB_ASSIGN_OR_RETURN(ColumnRef ref, ResolveColumn(motion, column));
    if (ref.constant) {
      FillFrames(ref.base, frames, ref.element_bytes, destination, stride);
      return Status::Ok();
    }
    plan->columns.push_back(ColumnRead{column, ref.element_bytes, destination, stride, ref});
    return Status::Ok();
  };
  if (!out.rotations.empty()) {
    size_t joints = request.joints.empty() ? e.joint_count : request.joints.size();
    auto* base = reinterpret_cast<std::byte*>(out.rotations.data());
    bool frame_major = request.order == PoseOrder::kFrameMajor;
    for (size_t i = 0; i < joints; ++i) {
      uint32_t joint = request.joints.empty() ? static_cast<uint32_t>(i) : request.joints[i];
      std::byte* destination = base + (frame_major ? i : i * frames) * sizeof(Quat);
      MOCAPDB_RETURN_IF_ERROR(
          add(joint, destination, frame_major ? joints * sizeof(Quat) : sizeof(Quat)));
    }
  }
  if (!out.root_positions.empty()) {
    auto* base = reinterpret_cast<std::byte*>(out.root_positions.data());
    if ((e.flags & ff::kFlagRootTranslated) != 0) {
      MOCAPDB_RETURN_IF_ERROR(add(e.joint_count, base, sizeof(Vec3)));
    } else {
      std::fill(out.root_positions.begin(), out.root_positions.end(), Vec3{});
    }
  }
  if (!out.translations.empty()) {
    auto* base = reinterpret_cast<std::byte*>(out.translations.data());
    for (uint32_t slot = 0; slot < e.translated_count; ++slot) {
      MOCAPDB_RETURN_IF_ERROR(
          add(e.joint_count + slot, base + slot * sizeof(Vec3), e.translated_count * sizeof(Vec3)));
    }
  }
  return Status::Ok();
}

}  // namespace mocapdb::internal
