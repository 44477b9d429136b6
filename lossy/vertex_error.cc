#include "lossy/vertex_error.h"

#include <algorithm>
#include <cmath>

namespace mocapdb::lossy {
namespace {

// r = a * b (Hamilton), binary64.
void MultiplyD(const double a[4], const double b[4], double r[4]) {
  r[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  r[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  r[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  r[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

void RotateD(const double q[4], const double v[3], double out[3]) {
  const double tx = 2.0 * (q[2] * v[2] - q[3] * v[1]);
  const double ty = 2.0 * (q[3] * v[0] - q[1] * v[2]);
  const double tz = 2.0 * (q[1] * v[1] - q[2] * v[0]);
  out[0] = v[0] + q[0] * tx + (q[2] * tz - q[3] * ty);
  out[1] = v[1] + q[0] * ty + (q[3] * tx - q[1] * tz);
  out[2] = v[2] + q[0] * tz + (q[1] * ty - q[2] * tx);
}

}  // namespace

Vec3 LocalTranslation(const Joint& joint, const Vec3* translations) {
  Vec3 local = joint.offset;
  if (joint.translation_slot < 0) return local;
  const Vec3& channel = translations[joint.translation_slot];
  for (Channel c : joint.channels) {
    if (!IsPosition(c)) continue;
    switch (AxisOf(c)) {
      case 0:
        local.x = channel.x;
        break;
      case 1:
        local.y = channel.y;
        break;
      default:
        local.z = channel.z;
        break;
    }
  }
  return local;
}

VertexErrorMeter::VertexErrorMeter(const Skeleton& skeleton, double shell)
    : skeleton_(skeleton), shell_(shell) {}

void VertexErrorMeter::WorldPose(const Quat* rotations, const Vec3* translations,
                                 std::vector<WorldJoint>* out) const {
  out->resize(skeleton_.joint_count());
  WorldPose(rotations, translations, 0, skeleton_.joint_count(), out);
}

void VertexErrorMeter::WorldPose(const Quat* rotations, const Vec3* translations, size_t begin,
                                 size_t end, std::vector<WorldJoint>* out) const {
  for (size_t j = begin; j < end; ++j) {
    const Joint& joint = skeleton_.joint(j);
    const Quat& q = rotations[j];
    double local[4] = {q.w, q.x, q.y, q.z};
    const double norm = std::sqrt(local[0] * local[0] + local[1] * local[1] + local[2] * local[2] +
                                  local[3] * local[3]);
    if (norm > 0) {
      for (double& c : local) c /= norm;
    } else {
      local[0] = 1;
      local[1] = local[2] = local[3] = 0;
    }
    const Vec3 t = LocalTranslation(joint, translations);
    const double offset[3] = {t.x, t.y, t.z};
    WorldJoint& world = (*out)[j];
    if (joint.parent < 0) {
      std::copy(local, local + 4, world.rotation);
      std::copy(offset, offset + 3, world.position);
      continue;
    }
    const WorldJoint& parent = (*out)[joint.parent];
    MultiplyD(parent.rotation, local, world.rotation);
    double moved[3];
    RotateD(parent.rotation, offset, moved);
    for (int a = 0; a < 3; ++a) world.position[a] = parent.position[a] + moved[a];
  }
}

void VertexErrorMeter::JointErrors(const std::vector<WorldJoint>& a,
                                   const std::vector<WorldJoint>& b, double* errors) const {
  JointErrors(a, b, 0, a.size(), errors);
}

void VertexErrorMeter::JointErrors(const std::vector<WorldJoint>& a,
                                   const std::vector<WorldJoint>& b, size_t begin, size_t end,
                                   double* errors) const {
  for (size_t j = begin; j < end; ++j) {
    double worst = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      double v[3] = {0, 0, 0};
      v[axis] = shell_;
      double va[3], vb[3];
      RotateD(a[j].rotation, v, va);
      RotateD(b[j].rotation, v, vb);
      double d2 = 0.0;
      for (int c = 0; c < 3; ++c) {
        const double d = (a[j].position[c] + va[c]) - (b[j].position[c] + vb[c]);
        d2 += d * d;
      }
      worst = std::max(worst, d2);
    }
    errors[j] = std::sqrt(worst);
  }
}

}  // namespace mocapdb::lossy
