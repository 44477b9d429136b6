// motion/euler.cc and motion/kinematics.cc (Eigen inside) against a reference
// written here in long double with no Eigen, on real CMU files: the float
// results may differ from exact math only by float rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mocapdb/bvh_reader.h"
#include "motion/euler.h"
#include "motion/kinematics.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

struct ReferenceQuat {
  long double w = 1, x = 0, y = 0, z = 0;
};

ReferenceQuat ReferenceProduct(const ReferenceQuat& a, const ReferenceQuat& b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

// R_c1 * R_c2 * R_c3 of a joint's rotation channels, in file order.
ReferenceQuat ReferenceJointRotation(const Joint& joint, const double* values) {
  constexpr long double kHalfRadiansPerDegree = 3.14159265358979323846264338327950288L / 360.0L;
  ReferenceQuat q;
  for (size_t i = 0; i < joint.channels.size(); ++i) {
    if (!IsRotation(joint.channels[i])) continue;
    long double half = values[i] * kHalfRadiansPerDegree;
    ReferenceQuat axis{std::cos(half), 0, 0, 0};
    int a = AxisOf(joint.channels[i]);
    (a == 0 ? axis.x : a == 1 ? axis.y : axis.z) = std::sin(half);
    q = ReferenceProduct(q, axis);
  }
  return q;
}

// The geodesic angle between a float Quat and a reference rotation, in long
// double: 2 atan2(|vec(r)|, |w(r)|) with r = q conj(ref), which resolves tiny
// angles (acos of a dot product would not); q and -q are equal.
double AngleTo(const Quat& q, const ReferenceQuat& reference) {
  ReferenceQuat r =
      ReferenceProduct(ReferenceQuat{q.w, q.x, q.y, q.z},
                       ReferenceQuat{reference.w, -reference.x, -reference.y, -reference.z});
  return static_cast<double>(
      2.0L * std::atan2(std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z), std::fabs(r.w)));
}

// The numbers after the "Frame Time:" line, frame-major: the file's raw channel values.
std::vector<double> RawChannelValues(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && line.find("Frame Time:") == std::string::npos) {
  }
  std::vector<double> values;
  double value;
  while (in >> value) values.push_back(value);
  return values;
}

// Two CMU files (31 and 99 joints) under `data`, read; a file that does not
// read fails the test and is left out.
std::vector<std::pair<std::filesystem::path, Motion>> ReadReferenceFiles(
    const std::filesystem::path& data) {
  std::vector<std::pair<std::filesystem::path, Motion>> files;
  for (const char* name : {"bvh/cmu-hahne/02_01.bvh", "bvh/cmu-iclone/006/006_01.bvh"}) {
    auto document = ReadBvhFile((data / name).string());
    EXPECT_TRUE(document.ok()) << name << ": " << document.status().ToString();
    if (document.ok()) files.emplace_back(data / name, std::move(document->motion));
  }
  return files;
}

TEST(DoubleReference, ImportedRotationsAreTheEulerAnglesRoundedOnceToFloat) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  for (const auto& [path, motion] : ReadReferenceFiles(data)) {
    SCOPED_TRACE(path.string());
    const Skeleton& skeleton = *motion.skeleton;
    std::vector<double> values = RawChannelValues(path);
    size_t channels = 0;
    for (size_t j = 0; j < skeleton.joint_count(); ++j)
      channels += skeleton.joint(j).channels.size();
    ASSERT_EQ(values.size(), channels * motion.frame_count);
    double worst = 0.0;
    for (uint32_t f = 0; f < motion.frame_count; ++f) {
      const double* at = values.data() + size_t{f} * channels;
      for (size_t j = 0; j < skeleton.joint_count(); ++j) {
        const Joint& joint = skeleton.joint(j);
        ReferenceQuat reference = ReferenceJointRotation(joint, at);
        double angle = AngleTo(motion.rotation(f, static_cast<uint32_t>(j)), reference);
        worst = std::max(worst, angle);
        at += joint.channels.size();
      }
    }
    // Rounding the four components to float moves the angle by about 1e-7 (8.7e-8 measured).
    EXPECT_LT(worst, 2e-7) << "worst angle to the long double reference, radians";
  }
}

TEST(DoubleReference, GlobalPositionsMatchALongDoubleForwardKinematics) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  for (const auto& [path, motion] : ReadReferenceFiles(data)) {
    SCOPED_TRACE(path.string());
    const Skeleton& skeleton = *motion.skeleton;
    const size_t joints = skeleton.joint_count();
    std::vector<Vec3> positions = GlobalPositions(motion, FrameRange{0, motion.frame_count});
    std::vector<ReferenceQuat> rotation(joints);
    std::vector<std::array<long double, 3>> position(joints);
    double worst_relative = 0.0;
    for (uint32_t f = 0; f < motion.frame_count; ++f) {
      for (size_t j = 0; j < joints; ++j) {
        const Joint& joint = skeleton.joint(j);
        Vec3 t =
            joint.translation_slot < 0
                ? joint.offset
                : LocalTranslation(
                      joint, motion.translation(f, static_cast<uint32_t>(joint.translation_slot)));
        const Quat& own = motion.rotation(f, static_cast<uint32_t>(j));
        ReferenceQuat local{own.w, own.x, own.y, own.z};
        if (joint.parent < 0) {
          rotation[j] = local;
          position[j] = {t.x, t.y, t.z};
        } else {
          const ReferenceQuat& p = rotation[joint.parent];
          ReferenceQuat moved =
              ReferenceProduct(ReferenceProduct(p, ReferenceQuat{0, t.x, t.y, t.z}),
                               ReferenceQuat{p.w, -p.x, -p.y, -p.z});
          position[j] = {position[joint.parent][0] + moved.x, position[joint.parent][1] + moved.y,
                         position[joint.parent][2] + moved.z};
          rotation[j] = ReferenceProduct(p, local);
        }
        const Vec3& actual = positions[f * joints + j];
        long double scale = 1.0L + std::fabs(position[j][0]) + std::fabs(position[j][1]) +
                            std::fabs(position[j][2]);
        long double error = std::fabs(actual.x - position[j][0]) +
                            std::fabs(actual.y - position[j][1]) +
                            std::fabs(actual.z - position[j][2]);
        worst_relative = std::max(worst_relative, static_cast<double>(error / scale));
      }
    }
    // Float rounding accumulated down a chain of up to ~20 joints, relative to the position.
    EXPECT_LT(worst_relative, 2e-6) << "worst error relative to the position's size";
  }
}

}  // namespace
}  // namespace mocapdb
