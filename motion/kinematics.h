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
// thread-safe; none allocates except GlobalPositions, GlobalPose (a KinematicChain) and the
// KinematicChain constructor.
//
// This is the one implementation of forward kinematics: the public API
// (include/mocapdb/kinematics.h), the pose features, foot sliding and path
// synthesis all step through it.
#pragma once

#include <span>
#include <vector>

#include "mocapdb/kinematics.h"
#include "mocapdb/motion.h"

namespace mocapdb {

// The joints whose world poses a subset needs: the subset and all its
// ancestors, ascending (a parent precedes its children in a Skeleton, so one
// pass over the chain computes them). Borrows the skeleton, which must outlive it.
class KinematicChain {
 public:
  // REQUIRES: every joint in `wanted` < skeleton.joint_count(). Empty: every joint.
  KinematicChain(const Skeleton& skeleton, std::span<const uint32_t> wanted);

  size_t size() const { return joints_.size(); }
  // The chain's joints, ascending; slot s is joints()[s].
  std::span<const uint32_t> joints() const { return joints_; }
  // The slot of `joint`, or -1 when the chain does not hold it.
  int32_t SlotOf(uint32_t joint) const { return slot_of_[joint]; }

  // One frame's world pose of the chain's joints: local_rotations[s] is the
  // frame's rotation of joints()[s]; translations are the frame's raw position
  // channel values of all translated joints (Motion::translation order).
  // REQUIRES: local_rotations, positions and rotations have size() entries;
  // translations has skeleton.translated_joints().size().
  void Pose(std::span<const Quat> local_rotations, std::span<const Vec3> translations,
            std::span<Vec3> positions, std::span<Quat> rotations) const;

 private:
  const Skeleton* skeleton_;
  std::vector<uint32_t> joints_;
  std::vector<int32_t> parent_slot_;  // -1 for a root
  std::vector<int32_t> root_slot_;    // the slot of each slot's root
  std::vector<int32_t> slot_of_;      // joint index -> slot, -1 if absent
};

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

// Checks a request of include/mocapdb/kinematics.h against a motion of
// `frame_count` frames and `joint_count` joints, and the buffers' sizes;
// returns the number of joints per output frame.
Result<size_t> CheckWorldPoseRequest(uint32_t frame_count, size_t joint_count,
                                     const WorldPoseRequest& request, const WorldPoseBuffer& out);

// Copies the chain's pose of one frame into the requested joints' places.
// REQUIRES: `wanted` is the request's joint list the chain was built from.
void ScatterWorldPose(const KinematicChain& chain, std::span<const uint32_t> wanted,
                      std::span<const Vec3> chain_positions, std::span<const Quat> chain_rotations,
                      size_t output_frame, const WorldPoseBuffer& out);

}  // namespace mocapdb
