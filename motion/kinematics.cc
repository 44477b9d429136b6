#include "motion/kinematics.h"

#include <string>

#include "motion/eigen_conversions.h"

// The rotations and vector sums are Eigen's (Quaternionf product, q * v); the
// stored Quat/Vec3 values are converted at the edge of each joint's step.
namespace mocapdb {

Vec3 LocalTranslation(const Joint& joint, const Vec3& channel_values) {
  Vec3 t = joint.offset;
  for (Channel channel : joint.channels) {
    switch (channel) {
      case Channel::kXposition:
        t.x = channel_values.x;
        break;
      case Channel::kYposition:
        t.y = channel_values.y;
        break;
      case Channel::kZposition:
        t.z = channel_values.z;
        break;
      default:
        break;
    }
  }
  return t;
}

namespace {

// The one step of forward kinematics. A root (`parent` < 0) gets its true
// position; any other joint its position relative to its root, summed from
// its parent's relative one (`parent_is_root`: the parent's relative position
// is the origin). Its world rotation is exact either way.
void RootRelativeStep(const Joint& joint, const Quat& own, std::span<const Vec3> translations,
                      int32_t parent, bool parent_is_root, std::span<Vec3> positions,
                      std::span<Quat> rotations, size_t index) {
  const Vec3 local = joint.translation_slot < 0
                         ? joint.offset
                         : LocalTranslation(joint, translations[joint.translation_slot]);
  if (parent < 0) {
    positions[index] = local;
    rotations[index] = own;
    return;
  }
  const Eigen::Quaternionf parent_rotation = ToEigen(rotations[parent]);
  const Eigen::Vector3f moved = parent_rotation * ToEigen(local);
  positions[index] = FromEigen(parent_is_root ? moved : ToEigen(positions[parent]) + moved);
  rotations[index] = FromEigen(parent_rotation * ToEigen(own));
}

}  // namespace

KinematicChain::KinematicChain(const Skeleton& skeleton, std::span<const uint32_t> wanted)
    : skeleton_(&skeleton) {
  std::vector<bool> needed(skeleton.joint_count(), wanted.empty());
  for (uint32_t joint : wanted) {
    for (int32_t j = static_cast<int32_t>(joint); j >= 0 && !needed[j];
         j = skeleton.joint(j).parent) {
      needed[j] = true;
    }
  }
  slot_of_.assign(skeleton.joint_count(), -1);
  for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
    if (!needed[j]) continue;
    const int32_t slot = static_cast<int32_t>(joints_.size());
    slot_of_[j] = slot;
    joints_.push_back(j);
    const int32_t parent = skeleton.joint(j).parent;
    parent_slot_.push_back(parent < 0 ? -1 : slot_of_[parent]);
    root_slot_.push_back(parent < 0 ? slot : root_slot_[slot_of_[parent]]);
  }
}

void KinematicChain::Pose(std::span<const Quat> local_rotations, std::span<const Vec3> translations,
                          std::span<Vec3> positions, std::span<Quat> rotations) const {
  // Each joint's position is summed relative to its root and the root's
  // position added once at the end: a root hundreds of units from the origin
  // would otherwise round every addition down the chain at its own magnitude
  // (1.7e-4 cm on the iClone CMU rigs against 0.6e-4 this way).
  for (size_t s = 0; s < joints_.size(); ++s) {
    const int32_t parent = parent_slot_[s];
    RootRelativeStep(skeleton_->joint(joints_[s]), local_rotations[s], translations, parent,
                     parent >= 0 && parent_slot_[parent] < 0, positions, rotations, s);
  }
  for (size_t s = 0; s < joints_.size(); ++s) {
    if (parent_slot_[s] < 0) continue;
    positions[s] = FromEigen(ToEigen(positions[root_slot_[s]]) + ToEigen(positions[s]));
  }
}

void GlobalPose(const Motion& motion, uint32_t frame, std::span<Vec3> positions,
                std::span<Quat> rotations) {
  const KinematicChain chain(*motion.skeleton, {});
  chain.Pose(std::span<const Quat>(motion.rotations)
                 .subspan(size_t{frame} * motion.joint_count(), motion.joint_count()),
             std::span<const Vec3>(motion.translations)
                 .subspan(size_t{frame} * motion.translated_count(), motion.translated_count()),
             positions, rotations);
}

void EndSitePositions(const Skeleton& skeleton, std::span<const Vec3> positions,
                      std::span<const Quat> rotations, std::span<Vec3> out) {
  for (size_t s = 0; s < skeleton.end_sites().size(); ++s) {
    const EndSite& site = skeleton.end_sites()[s];
    out[s] = FromEigen(ToEigen(positions[site.parent]) +
                       ToEigen(rotations[site.parent]) * ToEigen(site.offset));
  }
}

std::vector<Vec3> GlobalPositions(const Motion& motion, FrameRange range) {
  const size_t joints = motion.joint_count();
  std::vector<Vec3> result(size_t{range.size()} * joints);
  // Cannot fail: the range is within the motion (REQUIRES) and the buffers fit.
  (void)ComputeWorldPoses(motion, {range, {}}, {result, {}});
  return result;
}

Result<size_t> CheckWorldPoseRequest(uint32_t frame_count, size_t joint_count,
                                     const WorldPoseRequest& request, const WorldPoseBuffer& out) {
  if (request.frames.begin > request.frames.end || request.frames.end > frame_count) {
    return Status::InvalidArgument("world poses: frames [" + std::to_string(request.frames.begin) +
                                   ", " + std::to_string(request.frames.end) +
                                   ") are not inside the motion's " + std::to_string(frame_count));
  }
  for (uint32_t joint : request.joints) {
    if (joint >= joint_count) {
      return Status::InvalidArgument("world poses: joint " + std::to_string(joint) +
                                     " is out of range (" + std::to_string(joint_count) +
                                     " joints)");
    }
  }
  const size_t width = request.joints.empty() ? joint_count : request.joints.size();
  const size_t expected = size_t{request.frames.size()} * width;
  if ((!out.positions.empty() && out.positions.size() != expected) ||
      (!out.rotations.empty() && out.rotations.size() != expected)) {
    return Status::InvalidArgument("world poses: the buffers must hold " +
                                   std::to_string(expected) + " entries (frames x joints)");
  }
  return width;
}

void ScatterWorldPose(const KinematicChain& chain, std::span<const uint32_t> wanted,
                      std::span<const Vec3> chain_positions, std::span<const Quat> chain_rotations,
                      size_t output_frame, const WorldPoseBuffer& out) {
  const size_t width = wanted.empty() ? chain.size() : wanted.size();
  for (size_t i = 0; i < width; ++i) {
    const size_t slot = wanted.empty() ? i : static_cast<size_t>(chain.SlotOf(wanted[i]));
    if (!out.positions.empty()) out.positions[output_frame * width + i] = chain_positions[slot];
    if (!out.rotations.empty()) out.rotations[output_frame * width + i] = chain_rotations[slot];
  }
}

Status ComputeWorldPoses(const Motion& motion, const WorldPoseRequest& request,
                         const WorldPoseBuffer& out) {
  if (auto checked = CheckWorldPoseRequest(motion.frame_count, motion.joint_count(), request, out);
      !checked.ok()) {
    return checked.status();
  }
  const KinematicChain chain(*motion.skeleton, request.joints);
  const size_t size = chain.size();
  std::vector<Quat> local(size), rotations(size);
  std::vector<Vec3> positions(size);
  for (uint32_t f = request.frames.begin; f < request.frames.end; ++f) {
    const std::span<const Vec3> translations(
        motion.translations.data() + size_t{f} * motion.translated_count(),
        motion.translated_count());
    const size_t row = size_t{f - request.frames.begin} * size;
    if (request.joints.empty()) {
      // Every joint in joint order: the motion's rotations are the chain's, and
      // the output rows are its slots (no gather, no scatter).
      chain.Pose(std::span<const Quat>(motion.rotations).subspan(size_t{f} * size, size),
                 translations, out.positions.empty() ? positions : out.positions.subspan(row, size),
                 out.rotations.empty() ? rotations : out.rotations.subspan(row, size));
      continue;
    }
    for (size_t s = 0; s < size; ++s) local[s] = motion.rotation(f, chain.joints()[s]);
    chain.Pose(local, translations, positions, rotations);
    ScatterWorldPose(chain, request.joints, positions, rotations, f - request.frames.begin, out);
  }
  return Status::Ok();
}

}  // namespace mocapdb
