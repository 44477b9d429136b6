// The part of sampling shared by Database::Sample and Sampler (sample.h):
// checking a request and writing one pose from two frames, given where each
// column's element of each frame lies. Internal to engine/.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "mocapdb/sample.h"
#include "motion/rotation.h"

namespace mocapdb::internal {

struct SampleShape {
  uint32_t joint_count = 0;
  uint32_t translated_count = 0;
  bool root_translated = false;  // translation slot 0 is joint 0's position
};

// InvalidArgument (naming the database and motion) unless options.joints and
// the buffer sizes fit the shape. Builds no message when they fit.
Status CheckSampleRequest(const SampleShape& shape, const SampleOptions& options,
                          const PoseBuffer& out, const std::string& path, std::string_view key);

// Writes the pose of `point` into `out`. rotation_at(i, joint, k) returns the
// rotation of `joint` (output position i) in point.frames[k];
// translation_at(slot, k) the position of translation slot `slot`.
// REQUIRES: CheckSampleRequest passed.
template <typename RotationAt, typename TranslationAt>
void WritePose(const SampleShape& shape, const SamplePoint& point, const SampleOptions& options,
               const PoseBuffer& out, RotationAt&& rotation_at, TranslationAt&& translation_at) {
  const float alpha = static_cast<float>(point.alpha);
  const bool blend = alpha != 0.0f;
  const uint32_t joints =
      options.joints.empty() ? shape.joint_count : static_cast<uint32_t>(options.joints.size());
  if (!out.rotations.empty()) {
    constexpr uint32_t kBatch = 64;
    const Quat* from[kBatch];
    const Quat* to[kBatch];
    for (uint32_t start = 0; start < joints; start += kBatch) {
      const uint32_t n = joints - start < kBatch ? joints - start : kBatch;
      for (uint32_t k = 0; k < n; ++k) {
        const uint32_t i = start + k;
        const uint32_t joint = options.joints.empty() ? i : options.joints[i];
        from[k] = rotation_at(i, joint, 0);
        if (blend) to[k] = rotation_at(i, joint, 1);
      }
      if (blend) {
        SlerpJoints(from, to, n, alpha, out.rotations.data() + start);
      } else {
        for (uint32_t k = 0; k < n; ++k) out.rotations[start + k] = *from[k];
      }
    }
  }
  auto position = [&](uint32_t slot) {
    const Vec3& a = *translation_at(slot, 0);
    return blend ? Lerp(a, *translation_at(slot, 1), alpha) : a;
  };
  if (!out.root_positions.empty()) {
    out.root_positions[0] = shape.root_translated ? position(0) : Vec3{};
  }
  for (uint32_t slot = 0; slot < out.translations.size(); ++slot) {
    out.translations[slot] = position(slot);
  }
}

}  // namespace mocapdb::internal
