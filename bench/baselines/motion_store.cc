#include "bench/baselines/motion_store.h"

namespace mocapdb::bench {

Result<uint32_t> CheckRequest(const GetRequest& request, const PoseBuffer& out,
                              uint32_t frame_count, uint32_t joint_count) {
  if (request.order != PoseOrder::kFrameMajor) {
    return Status::NotSupported("the benchmark stores fill frame-major buffers only");
  }
  if (request.frames.begin > request.frames.end || request.frames.end > frame_count) {
    return Status::InvalidArgument("frame range [" + std::to_string(request.frames.begin) + ", " +
                                   std::to_string(request.frames.end) + ") outside 0.." +
                                   std::to_string(frame_count));
  }
  for (uint32_t joint : request.joints) {
    if (joint >= joint_count) {
      return Status::InvalidArgument("joint " + std::to_string(joint) + " of a motion with " +
                                     std::to_string(joint_count) + " joints");
    }
  }
  uint32_t joints = request.joints.empty() ? joint_count : uint32_t(request.joints.size());
  size_t frames = request.frames.size();
  if (!out.rotations.empty() && out.rotations.size() < frames * joints) {
    return Status::InvalidArgument("rotation buffer too small");
  }
  if (!out.root_positions.empty() && out.root_positions.size() < frames) {
    return Status::InvalidArgument("root position buffer too small");
  }
  if (!out.translations.empty()) {
    return Status::NotSupported("the benchmark stores return root positions, not translations");
  }
  return joints;
}

}  // namespace mocapdb::bench
