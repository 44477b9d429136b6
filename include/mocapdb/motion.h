// Motion: the in-memory form of one clip, as parsed from BVH or generated.
//
// Per frame: one unit quaternion per joint (canonical, w >= 0; identity for a
// joint without rotation channels) and, for every translated joint (a joint
// with position channels, see Skeleton::translated_joints), its raw position
// channel values as a Vec3 (axes without a channel are 0). The root position of
// the paper is the translation of joint 0 when joint 0 has position channels.
//
// Storage is frame-major: rotation(f, j) = rotations[f * joint_count + j],
// translation(f, s) = translations[f * translated_count + s].
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "mocapdb/quaternion.h"
#include "mocapdb/skeleton.h"

namespace mocapdb {

// A half-open frame range [begin, end).
struct FrameRange {
  uint32_t begin = 0;
  uint32_t end = 0;
  uint32_t size() const { return end > begin ? end - begin : 0; }
};

struct Motion {
  std::shared_ptr<const Skeleton> skeleton;
  double frame_time = 0.0;  // seconds per frame, as in the file (may be 0)
  uint32_t frame_count = 0;
  std::vector<Quat> rotations;     // frame_count * joint_count
  std::vector<Vec3> translations;  // frame_count * translated_joints().size()

  size_t joint_count() const { return skeleton->joint_count(); }
  size_t translated_count() const { return skeleton->translated_joints().size(); }
  const Quat& rotation(uint32_t frame, uint32_t joint) const {
    return rotations[size_t{frame} * joint_count() + joint];
  }
  const Vec3& translation(uint32_t frame, uint32_t slot) const {
    return translations[size_t{frame} * translated_count() + slot];
  }
  // The root position of a frame: the translation of joint 0, or (0, 0, 0)
  // if joint 0 has no position channels.
  Vec3 RootPosition(uint32_t frame) const;

  // The frames [range.begin, range.end) as a new motion sharing the skeleton.
  // REQUIRES: range.end <= frame_count.
  Motion Slice(FrameRange range) const;
};

}  // namespace mocapdb
