// The error of spec/format.md 5.3.1, as the lossy encoder measures it: world
// poses by the forward kinematics of include/mocapdb/kinematics.h in binary64,
// and per joint the largest displacement of its three virtual vertices (at the
// shell distance along the joint's axes) between two poses. Internal to
// lossy/; the tests check the encoder with a forward kinematics of their own.
#pragma once

#include <cstdint>
#include <vector>

#include "mocapdb/quaternion.h"
#include "mocapdb/skeleton.h"

namespace mocapdb::lossy {

struct WorldJoint {
  double rotation[4] = {1, 0, 0, 0};  // w, x, y, z, normalized
  double position[3] = {0, 0, 0};
};

// Thread-compatible: one meter per thread.
class VertexErrorMeter {
 public:
  VertexErrorMeter(const Skeleton& skeleton, double shell);

  // The world pose of one frame: `rotations` has one Quat per joint,
  // `translations` one Vec3 per translated joint (Motion's rule). *out gets
  // joint_count entries.
  void WorldPose(const Quat* rotations, const Vec3* translations,
                 std::vector<WorldJoint>* out) const;
  // The same for joints [begin, end) only, the others' entries of *out (sized
  // joint_count) taken as they are: a subtree after a change inside it.
  void WorldPose(const Quat* rotations, const Vec3* translations, size_t begin, size_t end,
                 std::vector<WorldJoint>* out) const;

  // errors[j] = max over joint j's virtual vertices of |vertex in a - vertex in b|,
  // for every joint, or for joints [begin, end).
  void JointErrors(const std::vector<WorldJoint>& a, const std::vector<WorldJoint>& b,
                   double* errors) const;
  void JointErrors(const std::vector<WorldJoint>& a, const std::vector<WorldJoint>& b, size_t begin,
                   size_t end, double* errors) const;

 private:
  const Skeleton& skeleton_;
  double shell_;
};

// The local translation of `joint`: its OFFSET with every axis that has a
// position channel replaced by the channel's value (spec/bvh.md section 5).
Vec3 LocalTranslation(const Joint& joint, const Vec3* translations);

}  // namespace mocapdb::lossy
