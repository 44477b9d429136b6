#include "mocapdb/motion.h"

namespace mocapdb {

Vec3 Motion::RootPosition(uint32_t frame) const {
  const Joint& root = skeleton->joint(0);
  if (root.translation_slot < 0) return Vec3{};
  return translation(frame, static_cast<uint32_t>(root.translation_slot));
}

Motion Motion::Slice(FrameRange range) const {
  Motion out;
  out.skeleton = skeleton;
  out.frame_time = frame_time;
  out.frame_count = range.size();
  size_t joints = joint_count();
  size_t translated = translated_count();
  out.rotations.assign(rotations.begin() + range.begin * joints,
                       rotations.begin() + range.end * joints);
  out.translations.assign(translations.begin() + range.begin * translated,
                          translations.begin() + range.end * translated);
  return out;
}

}  // namespace mocapdb
