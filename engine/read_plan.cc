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
  plan->column_count = 0;
  if (plan->verify) MOCAPDB_RETURN_IF_ERROR(VerifyHeaderRegion(motion));
  const size_t joints = request.joints.empty() ? e.joint_count : request.joints.size();
  const size_t most = (out.rotations.empty() ? 0 : joints) + (out.root_positions.empty() ? 0 : 1) +
                      (out.translations.empty() ? 0 : e.translated_count);
  if (plan->slots.size() < most) plan->slots.resize(most);
  // Every column is checked straight into the next free slot (a small Get
  // resolves nine: a Result per column, read back and copied into the plan,
  // was a third of its cost). A constant column is written now and leaves
  // its slot free. Returns why the column is refused, or nullptr.
  const ColumnChecker checker(motion);
  ColumnRead* const slots = plan->slots.data();
  uint32_t count = 0;
  auto add = [&](uint32_t column, std::byte* destination, size_t stride) -> const char* {
    ColumnRead& read = slots[count];
    if (const char* why = checker.Check(column, &read.ref)) return why;
    if (read.ref.constant) {
      FillFrames(read.ref.base, frames, read.ref.element_bytes, destination, stride);
      return nullptr;
    }
    read.column = column;
    read.element_bytes = read.ref.element_bytes;
    read.destination = destination;
    read.destination_stride = stride;
    ++count;
    return nullptr;
  };
  if (!out.rotations.empty()) {
    auto* base = reinterpret_cast<std::byte*>(out.rotations.data());
    const bool frame_major = request.order == PoseOrder::kFrameMajor;
    const size_t stride = frame_major ? joints * sizeof(Quat) : sizeof(Quat);
    for (size_t i = 0; i < joints; ++i) {
      const uint32_t joint = request.joints.empty() ? static_cast<uint32_t>(i) : request.joints[i];
      std::byte* destination = base + (frame_major ? i : i * frames) * sizeof(Quat);
      if (const char* why = add(joint, destination, stride)) {
        return ColumnRefused(motion, joint, why);
      }
    }
  }
  if (!out.root_positions.empty()) {
    auto* base = reinterpret_cast<std::byte*>(out.root_positions.data());
    if ((e.flags & ff::kFlagRootTranslated) != 0) {
      if (const char* why = add(e.joint_count, base, sizeof(Vec3))) {
        return ColumnRefused(motion, e.joint_count, why);
      }
    } else {
      std::fill(out.root_positions.begin(), out.root_positions.end(), Vec3{});
    }
  }
  if (!out.translations.empty()) {
    auto* base = reinterpret_cast<std::byte*>(out.translations.data());
    for (uint32_t slot = 0; slot < e.translated_count; ++slot) {
      const uint32_t column = e.joint_count + slot;
      if (const char* why =
              add(column, base + slot * sizeof(Vec3), e.translated_count * sizeof(Vec3))) {
        return ColumnRefused(motion, column, why);
      }
    }
  }
  plan->column_count = count;
  return Status::Ok();
}

}  // namespace mocapdb::internal
