#include "motion/kinematics.h"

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

void GlobalPose(const Motion& motion, uint32_t frame, std::span<Vec3> positions,
                std::span<Quat> rotations) {
  const Skeleton& skeleton = *motion.skeleton;
  for (size_t j = 0; j < skeleton.joint_count(); ++j) {
    const Joint& joint = skeleton.joint(j);
    Vec3 local =
        joint.translation_slot < 0
            ? joint.offset
            : LocalTranslation(
                  joint, motion.translation(frame, static_cast<uint32_t>(joint.translation_slot)));
    const Quat& own = motion.rotation(frame, static_cast<uint32_t>(j));
    // Parents precede children (Skeleton guarantees it), so one pass suffices.
    if (joint.parent < 0) {
      positions[j] = local;
      rotations[j] = own;
    } else {
      const Eigen::Quaternionf parent_rotation = ToEigen(rotations[joint.parent]);
      positions[j] = FromEigen(ToEigen(positions[joint.parent]) + parent_rotation * ToEigen(local));
      rotations[j] = FromEigen(parent_rotation * ToEigen(own));
    }
  }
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
  std::vector<Quat> rotations(joints);
  for (uint32_t f = range.begin; f < range.end; ++f) {
    std::span<Vec3> positions(result.data() + size_t{f - range.begin} * joints, joints);
    GlobalPose(motion, f, positions, rotations);
  }
  return result;
}

}  // namespace mocapdb
