// ComputeWorldPoses (include/mocapdb/kinematics.h) against a forward kinematics
// written here from scratch: double precision, 3x3 matrices built from the BVH
// text's Euler angles (no quaternion, no Eigen), on every shared rig.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "mocapdb/bvh_reader.h"
#include "mocapdb/kinematics.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

using Matrix = std::array<std::array<double, 3>, 3>;
using Vector = std::array<double, 3>;

Matrix Multiply(const Matrix& a, const Matrix& b) {
  Matrix c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
  return c;
}

Vector Apply(const Matrix& m, const Vector& v) {
  return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
          m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
          m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

Matrix AxisRotation(int axis, double degrees) {
  const double r = degrees * 3.14159265358979323846 / 180.0, c = std::cos(r), s = std::sin(r);
  switch (axis) {
    case 0:
      return Matrix{{{1, 0, 0}, {0, c, -s}, {0, s, c}}};
    case 1:
      return Matrix{{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}};
    default:
      return Matrix{{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}};
  }
}

// The channel values of every frame, as the text has them (double).
std::vector<double> ChannelValues(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && line.find("Frame Time") == std::string::npos) {
  }
  std::vector<double> values;
  double value;
  while (in >> value) values.push_back(value);
  return values;
}

struct ReferencePose {
  std::vector<Vector> positions;
  std::vector<Matrix> rotations;
};

// World pose of one frame: channels c1 c2 c3 compose R = R_c1 R_c2 R_c3; a
// position channel replaces its axis of the OFFSET (spec/bvh.md 5).
ReferencePose Reference(const Skeleton& skeleton, const double* values) {
  ReferencePose pose;
  for (const Joint& joint : skeleton.joints()) {
    Vector local{joint.offset.x, joint.offset.y, joint.offset.z};
    Matrix rotation{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    for (Channel channel : joint.channels) {
      const double value = *values++;
      if (IsPosition(channel)) {
        local[AxisOf(channel)] = static_cast<float>(value);
      } else {
        rotation = Multiply(rotation, AxisRotation(AxisOf(channel), value));
      }
    }
    if (joint.parent < 0) {
      pose.positions.push_back(local);
      pose.rotations.push_back(rotation);
    } else {
      const Vector moved = Apply(pose.rotations[joint.parent], local);
      const Vector& base = pose.positions[joint.parent];
      pose.positions.push_back({base[0] + moved[0], base[1] + moved[1], base[2] + moved[2]});
      pose.rotations.push_back(Multiply(pose.rotations[joint.parent], rotation));
    }
  }
  return pose;
}

Matrix MatrixOf(const Quat& q) {
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  return Matrix{{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                 {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                 {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
}

TEST(WorldPoses, EqualAnIndependentDoubleForwardKinematicsOnEverySharedRig) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  const std::vector<std::filesystem::path> files = testing::FilesUnder(data / "bvh", ".bvh");
  ASSERT_FALSE(files.empty());
  for (const std::filesystem::path& path : files) {
    SCOPED_TRACE(path.string());
    auto document = ReadBvhFile(path.string());
    ASSERT_TRUE(document.ok()) << document.status().ToString();
    const Motion& motion = document->motion;
    const Skeleton& skeleton = *motion.skeleton;
    const size_t joints = motion.joint_count();
    const std::vector<double> values = ChannelValues(path);
    const uint32_t frames = std::min<uint32_t>(
        motion.frame_count, static_cast<uint32_t>(values.size() / skeleton.channel_count()));
    std::vector<Vec3> positions(size_t{frames} * joints);
    std::vector<Quat> rotations(size_t{frames} * joints);
    ASSERT_TRUE(ComputeWorldPoses(motion, {{0, frames}, {}}, {positions, rotations}).ok());
    double worst_position = 0, worst_rotation = 0;
    for (uint32_t f = 0; f < frames; ++f) {
      const ReferencePose reference =
          Reference(skeleton, values.data() + size_t{f} * skeleton.channel_count());
      for (size_t j = 0; j < joints; ++j) {
        const Vec3& p = positions[f * joints + j];
        const Vector& r = reference.positions[j];
        worst_position = std::max(
            {worst_position, std::fabs(p.x - r[0]), std::fabs(p.y - r[1]), std::fabs(p.z - r[2])});
        const Matrix m = MatrixOf(rotations[f * joints + j]);
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b)
            worst_rotation =
                std::max(worst_rotation, std::fabs(m[a][b] - reference.rotations[j][a][b]));
      }
    }
    EXPECT_LE(worst_position, 1e-4) << "skeleton units";
    EXPECT_LE(worst_rotation, 1e-5) << "rotation matrix entries";
  }
}

TEST(WorldPoses, AJointSubsetAndFrameRangeEqualTheWholeComputation) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  auto document = ReadBvhFile((data / "bvh/cmu-iclone/006/006_01.bvh").string());
  ASSERT_TRUE(document.ok()) << document.status().ToString();
  const Motion& motion = document->motion;
  const size_t joints = motion.joint_count();
  std::vector<Vec3> all(size_t{motion.frame_count} * joints);
  std::vector<Quat> all_rotations(all.size());
  ASSERT_TRUE(ComputeWorldPoses(motion, {{0, motion.frame_count}, {}}, {all, all_rotations}).ok());
  const std::vector<uint32_t> subset = {static_cast<uint32_t>(joints - 1), 0, 17, 17};
  const FrameRange range{10, 40};
  std::vector<Vec3> positions(range.size() * subset.size());
  std::vector<Quat> rotations(positions.size());
  ASSERT_TRUE(ComputeWorldPoses(motion, {range, subset}, {positions, rotations}).ok());
  for (uint32_t f = range.begin; f < range.end; ++f) {
    for (size_t i = 0; i < subset.size(); ++i) {
      const size_t at = (f - range.begin) * subset.size() + i;
      EXPECT_EQ(positions[at], all[f * joints + subset[i]]);
      EXPECT_EQ(rotations[at], all_rotations[f * joints + subset[i]]);
    }
  }
  std::vector<Vec3> only_positions(range.size() * subset.size());
  ASSERT_TRUE(ComputeWorldPoses(motion, {range, subset}, {only_positions, {}}).ok());
  EXPECT_EQ(only_positions, positions);
}

TEST(WorldPoses, BadRequestsAreInvalidArgumentNotReadsPastTheEnd) {
  auto document = ReadBvh(
      "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n"
      " End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n0 0 0\n0 0 "
      "90\n");
  ASSERT_TRUE(document.ok()) << document.status().ToString();
  const Motion& motion = document->motion;
  std::vector<Vec3> two(2), three(3);
  const uint32_t bad_joint[] = {1};
  EXPECT_EQ(ComputeWorldPoses(motion, {{0, 3}, {}}, {three, {}}).code(),
            Status::Code::kInvalidArgument);
  EXPECT_EQ(ComputeWorldPoses(motion, {{0, 2}, bad_joint}, {two, {}}).code(),
            Status::Code::kInvalidArgument);
  EXPECT_EQ(ComputeWorldPoses(motion, {{0, 2}, {}}, {three, {}}).code(),
            Status::Code::kInvalidArgument);
  EXPECT_TRUE(ComputeWorldPoses(motion, {{0, 2}, {}}, {two, {}}).ok());
}

}  // namespace
}  // namespace mocapdb
