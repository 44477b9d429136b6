#include "synthesis/continuation.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mocapdb {

double Heading(const Quat& q) {
  Vec3 forward = Rotate(q, Vec3{0.0f, 0.0f, 1.0f});
  if (std::hypot(forward.x, forward.z) < 1e-6) return 0.0;
  return std::atan2(double{forward.x}, double{forward.z});
}

Quat RotationAboutY(double radians) {
  return Quat{static_cast<float>(std::cos(radians / 2)), 0.0f,
              static_cast<float>(std::sin(radians / 2)), 0.0f};
}

void AppendContinuation(const Motion& chunk, uint32_t crossfade_frames, Motion* output) {
  const size_t joints = output->joint_count();
  const size_t translated = output->translated_count();
  const uint32_t last = output->frame_count - 1;
  const uint32_t frames = chunk.frame_count;
  const uint32_t fade = std::min(crossfade_frames, frames);

  const Quat turn =
      RotationAboutY(Heading(output->rotation(last, 0)) - Heading(chunk.rotation(0, 0)));
  std::vector<Quat> delta(joints);
  for (size_t j = 0; j < joints; ++j) {
    Quat first = chunk.rotation(0, static_cast<uint32_t>(j));
    if (j == 0) first = Multiply(turn, first);
    delta[j] =
        Canonical(Multiply(output->rotation(last, static_cast<uint32_t>(j)), Conjugate(first)));
  }

  const int32_t root_slot = output->skeleton->joint(0).translation_slot;
  Vec3 anchor, step, chunk_origin;
  if (root_slot >= 0) {
    anchor = output->RootPosition(last);
    Vec3 before = last > 0 ? output->RootPosition(last - 1) : anchor;
    step = Vec3{anchor.x - before.x, anchor.y - before.y, anchor.z - before.z};
    chunk_origin = chunk.RootPosition(0);
  }

  output->rotations.reserve(output->rotations.size() + size_t{frames} * joints);
  output->translations.reserve(output->translations.size() + size_t{frames} * translated);
  for (uint32_t f = 0; f < frames; ++f) {
    const double share = f < fade ? 1.0 - double(f + 1) / (fade + 1) : 0.0;
    for (size_t j = 0; j < joints; ++j) {
      Quat q = chunk.rotation(f, static_cast<uint32_t>(j));
      if (j == 0) q = Multiply(turn, q);
      if (share > 0.0) q = Multiply(SlerpFromIdentity(delta[j], share), q);
      output->rotations.push_back(Canonical(Normalized(q)));
    }
    for (size_t s = 0; s < translated; ++s) {
      Vec3 p = chunk.translation(f, static_cast<uint32_t>(s));
      if (static_cast<int32_t>(s) == root_slot) {
        Vec3 moved = Rotate(turn, Vec3{p.x - chunk_origin.x, 0.0f, p.z - chunk_origin.z});
        float lift = static_cast<float>(share) * (anchor.y + step.y - chunk_origin.y);
        p = Vec3{anchor.x + step.x + moved.x, p.y + lift, anchor.z + step.z + moved.z};
      }
      output->translations.push_back(p);
    }
  }
  output->frame_count += frames;
}

}  // namespace mocapdb
