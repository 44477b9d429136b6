// Forward kinematics: global joint positions and rotations of a motion's frames.
//
// The position-channel rule (spec/bvh.md section 5), chosen explicitly because
// BVH leaves it open:
//   A joint's local translation is its OFFSET, except that on every axis that
//   has a position channel the channel value REPLACES the OFFSET component
//   (Blender's rule). Axes without a channel keep the OFFSET component.
// Tools that instead ADD the channel values to the OFFSET agree with this rule
// whenever such a joint's OFFSET is 0 on its channel axes, as in the CMU files;
// they differ on files like the iClone CMU rigs or pymo_walk, whose root OFFSET
// is not zero. The raw channel values stay in Motion::translations, so a caller
// who wants the other rule has what it needs.
//
// Per joint j with parent p (roots: p is the identity at the origin):
//   global_rotation[j] = global_rotation[p] * rotation(f, j)
//   global_position[j] = global_position[p] + Rotate(global_rotation[p], local_translation(j))
// An End Site hangs from its joint like a child joint with no channels:
//   position = global_position[j] + Rotate(global_rotation[j], site.offset).
// Arithmetic is float32, Eigen's (Quaternionf, Vector3f) in the .cc; the values in
// and out are mocapdb's Quat/Vec3 (include/mocapdb/quaternion.h). All functions are pure and
// thread-safe; none allocates except GlobalPositions.
#pragma once

#include <span>
#include <vector>

#include "mocapdb/motion.h"

namespace mocapdb {

// The local translation of a joint given the raw values of its position
// channels (`channel_values`, absent axes ignored): see the rule above.
Vec3 LocalTranslation(const Joint& joint, const Vec3& channel_values);

// The global position and rotation of every joint in frame `frame`.
// REQUIRES: frame < motion.frame_count; positions.size() and
// rotations.size() equal motion.joint_count().
void GlobalPose(const Motion& motion, uint32_t frame, std::span<Vec3> positions,
                std::span<Quat> rotations);

// End Site positions from a frame's global pose, in Skeleton::end_sites() order.
// REQUIRES: positions and rotations come from GlobalPose on the same skeleton;
// out.size() == skeleton.end_sites().size().
void EndSitePositions(const Skeleton& skeleton, std::span<const Vec3> positions,
                      std::span<const Quat> rotations, std::span<Vec3> out);

// Global joint positions of frames [range.begin, range.end), frame-major:
// result[(f - range.begin) * joint_count + j]. REQUIRES: range.end <= frame_count.
std::vector<Vec3> GlobalPositions(const Motion& motion, FrameRange range);

}  // namespace mocapdb
