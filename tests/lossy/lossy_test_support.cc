#include "tests/lossy/lossy_test_support.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <utility>

namespace mocapdb::testing {
namespace {

using Matrix = std::array<double, 9>;  // row-major
using Vector = std::array<double, 3>;

Matrix MatrixOf(const Quat& q) {
  const double n =
      std::sqrt(double{q.w} * q.w + double{q.x} * q.x + double{q.y} * q.y + double{q.z} * q.z);
  const double w = q.w / n, x = q.x / n, y = q.y / n, z = q.z / n;
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

Matrix Times(const Matrix& a, const Matrix& b) {
  Matrix r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i * 3 + j] += a[i * 3 + k] * b[k * 3 + j];
  return r;
}

Vector Apply(const Matrix& a, const Vector& v) {
  return {a[0] * v[0] + a[1] * v[1] + a[2] * v[2], a[3] * v[0] + a[4] * v[1] + a[5] * v[2],
          a[6] * v[0] + a[7] * v[1] + a[8] * v[2]};
}

struct World {
  std::vector<Matrix> rotation;
  std::vector<Vector> position;
};

// spec/bvh.md 5: the OFFSET with each axis that has a position channel
// replaced by the channel's value.
World WorldOf(const Motion& motion, uint32_t frame) {
  const Skeleton& skeleton = *motion.skeleton;
  World world;
  world.rotation.resize(skeleton.joint_count());
  world.position.resize(skeleton.joint_count());
  for (size_t j = 0; j < skeleton.joint_count(); ++j) {
    const Joint& joint = skeleton.joint(j);
    Vector local = {joint.offset.x, joint.offset.y, joint.offset.z};
    if (joint.translation_slot >= 0) {
      const Vec3& t = motion.translation(frame, joint.translation_slot);
      const double values[3] = {t.x, t.y, t.z};
      for (Channel c : joint.channels) {
        if (static_cast<int>(c) < 3) local[static_cast<int>(c)] = values[static_cast<int>(c)];
      }
    }
    const Matrix rotation = MatrixOf(motion.rotation(frame, static_cast<uint32_t>(j)));
    if (joint.parent < 0) {
      world.rotation[j] = rotation;
      world.position[j] = local;
      continue;
    }
    const Vector moved = Apply(world.rotation[joint.parent], local);
    world.rotation[j] = Times(world.rotation[joint.parent], rotation);
    for (int a = 0; a < 3; ++a) world.position[j][a] = world.position[joint.parent][a] + moved[a];
  }
  return world;
}

Quat AxisAngle(double ax, double ay, double az, double angle) {
  const double n = std::sqrt(ax * ax + ay * ay + az * az);
  const double s = std::sin(angle / 2) / n;
  Quat q{static_cast<float>(std::cos(angle / 2)), static_cast<float>(ax * s),
         static_cast<float>(ay * s), static_cast<float>(az * s)};
  return Canonical(q);
}

const std::vector<Channel> kSix = {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                                   Channel::kZrotation, Channel::kYrotation, Channel::kXrotation};
const std::vector<Channel> kThree = {Channel::kZrotation, Channel::kYrotation, Channel::kXrotation};

}  // namespace

std::string ShapeName(LossyShape shape) {
  switch (shape) {
    case LossyShape::kDeepChain:
      return "deep-chain";
    case LossyShape::kLongOffsets:
      return "long-offsets";
    case LossyShape::kFastSpins:
      return "fast-spins";
    case LossyShape::kConstantJoints:
      return "constant-joints";
    case LossyShape::kBranchy:
      return "branchy";
  }
  return "?";
}

Motion LossyShapeMotion(LossyShape shape, uint32_t frames, uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  SkeletonBuilder builder;
  const uint32_t joints = shape == LossyShape::kDeepChain ? 40 : 12;
  const double length = shape == LossyShape::kLongOffsets ? 1000.0 : 10.0;
  for (uint32_t j = 0; j < joints; ++j) {
    int32_t parent = static_cast<int32_t>(j) - 1;
    if (shape == LossyShape::kBranchy && j > 1)
      parent = static_cast<int32_t>(j % 3 == 0 ? 0 : j - 1);
    Vec3 offset{static_cast<float>(length * unit(random)), static_cast<float>(length),
                static_cast<float>(length * unit(random))};
    // A joint with position channels mid-chain: its translation replaces the offset.
    const bool translated = j == 0 || j == joints / 2;
    std::string name = "joint";
    name += std::to_string(j);
    builder.AddJoint(std::move(name), parent, j == 0 ? Vec3{} : offset, translated ? kSix : kThree);
  }
  builder.AddEndSite(static_cast<int32_t>(joints - 1), Vec3{0, static_cast<float>(length), 0});
  Motion motion;
  motion.skeleton = *builder.Build();
  motion.frame_count = frames;
  motion.frame_time = 1.0 / 120;
  std::vector<std::array<double, 4>> axes(joints);
  for (auto& a : axes) a = {unit(random), unit(random), unit(random), unit(random)};
  for (uint32_t f = 0; f < frames; ++f) {
    const double t = f / 120.0;
    for (uint32_t j = 0; j < joints; ++j) {
      double angle = 0.8 * std::sin(2.0 * t * (1 + axes[j][3]) + j);
      if (shape == LossyShape::kFastSpins && j % 2 == 0)
        angle = 2.9 * f + j;  // ~166 degrees a frame
      if (shape == LossyShape::kConstantJoints && j % 3 != 0) angle = 0.3 * j;
      motion.rotations.push_back(AxisAngle(axes[j][0], axes[j][1], axes[j][2], angle));
    }
    for (size_t s = 0; s < motion.skeleton->translated_joints().size(); ++s) {
      const double scale = s == 0 ? 100.0 : length;
      motion.translations.push_back(Vec3{static_cast<float>(scale * std::sin(t)),
                                         static_cast<float>(scale + 3 * std::cos(3 * t)),
                                         static_cast<float>(scale * 0.5 * t)});
    }
  }
  return motion;
}

std::vector<double> VirtualVertexErrors(const Motion& source, const Motion& decoded, double shell) {
  const size_t joints = source.joint_count();
  std::vector<double> errors;
  errors.reserve(size_t{source.frame_count} * joints);
  for (uint32_t f = 0; f < source.frame_count; ++f) {
    const World a = WorldOf(source, f);
    const World b = WorldOf(decoded, f);
    for (size_t j = 0; j < joints; ++j) {
      double worst = 0.0;
      for (int axis = 0; axis < 3; ++axis) {
        Vector v{0, 0, 0};
        v[axis] = shell;
        const Vector va = Apply(a.rotation[j], v);
        const Vector vb = Apply(b.rotation[j], v);
        double d2 = 0.0;
        for (int c = 0; c < 3; ++c) {
          const double d = (a.position[j][c] + va[c]) - (b.position[j][c] + vb[c]);
          d2 += d * d;
        }
        worst = std::max(worst, std::sqrt(d2));
      }
      errors.push_back(worst);
    }
  }
  return errors;
}

}  // namespace mocapdb::testing
