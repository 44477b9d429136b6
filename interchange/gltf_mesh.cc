#include "interchange/gltf_mesh.h"

#include <cmath>

namespace mocapdb::interchange {
namespace {

using Vector = std::array<double, 3>;

Vector Cross(const Vector& a, const Vector& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

double Length(const Vector& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// The box's corners: 0-3 around `from`, 4-7 around `to`, in the same order.
// Each face is two triangles wound counter-clockwise seen from outside.
constexpr uint32_t kBoxTriangles[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7},
                                           {0, 1, 5}, {0, 5, 4}, {1, 2, 6}, {1, 6, 5},
                                           {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};

}  // namespace

BoneMesh BuildBoneMesh(const std::vector<Bone>& bones) {
  BoneMesh mesh;
  for (const Bone& bone : bones) {
    const Vector a{bone.from[0], bone.from[1], bone.from[2]};
    const Vector d{bone.to[0] - a[0], bone.to[1] - a[1], bone.to[2] - a[2]};
    const double length = Length(d);
    if (length < 1e-6) continue;
    const Vector e{d[0] / length, d[1] / length, d[2] / length};
    // A helper axis far from the bone's direction makes the cross product well conditioned.
    const Vector helper = std::fabs(e[1]) < 0.9 ? Vector{0, 1, 0} : Vector{1, 0, 0};
    Vector u = Cross(e, helper);
    const double u_length = Length(u);
    const double half_width = 0.08 * length;
    for (double& c : u) c *= half_width / u_length;
    const Vector v = Cross(e, u);  // |e| = 1, so |v| = half_width
    const uint32_t first = static_cast<uint32_t>(mesh.positions.size() / 3);
    for (int end = 0; end < 2; ++end) {
      for (int corner = 0; corner < 4; ++corner) {
        const double su = corner == 0 || corner == 3 ? 1 : -1;
        const double sv = corner < 2 ? 1 : -1;
        for (int axis = 0; axis < 3; ++axis) {
          mesh.positions.push_back(
              static_cast<float>(a[axis] + end * d[axis] + su * u[axis] + sv * v[axis]));
        }
        mesh.joints.insert(mesh.joints.end(), {bone.joint, 0, 0, 0});
        mesh.weights.insert(mesh.weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
      }
    }
    for (const auto& triangle : kBoxTriangles) {
      for (uint32_t corner : triangle) mesh.indices.push_back(first + corner);
    }
  }
  return mesh;
}

}  // namespace mocapdb::interchange
