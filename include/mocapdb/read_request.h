// What a Database::Get reads and where it writes: the frame range, joint subset and
// order wanted (GetRequest) and the caller-owned buffers (PoseBuffer). Part of the read
// vocabulary of database.h.
#pragma once

#include <cstdint>
#include <span>

#include "mocapdb/motion.h"
#include "mocapdb/quaternion.h"

namespace mocapdb {

enum class PoseOrder : uint8_t {
  kFrameMajor,  // rotations[f * joints + j]
  kJointMajor,  // rotations[j * frames + f]
};

struct GetRequest {
  FrameRange frames;                 // REQUIRES: frames.end <= frame_count
  std::span<const uint32_t> joints;  // joint indices in the order wanted; empty = all
  PoseOrder order = PoseOrder::kFrameMajor;
  bool verify_checksums = true;
};

// Caller-owned output of Get. Each span may be empty to skip that part.
struct PoseBuffer {
  std::span<Quat> rotations;       // frames.size() * (joints.size() or joint_count)
  std::span<Vec3> root_positions;  // frames.size(); (0,0,0) if joint 0 has no position channels
  std::span<Vec3> translations;    // frames.size() * translated_count, always frame-major
};

// The most one ReadMotion (and so Relayout, which decodes a whole motion)
// materializes: 1 GiB of rotations and translations (spec/limits.md 4).
inline constexpr uint64_t kMaxReadMotionBytes = uint64_t{1} << 30;

}  // namespace mocapdb
