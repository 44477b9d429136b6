// BVH -> glb (mocapdb's glTF writer) -> the scene reader (Assimp) gives the stored motion
// back: every joint's world position within float32 rounding of the skeleton's size and its
// world rotation within 1e-6 rad on the generated 31-joint rig. On the 100-joint Character
// Creator rig (finger chains 20 deep) the scene reader's float32 world matrices, resolved back
// into local rotations, leave 2.1e-5 rad (006_01, measured): bounded at 1e-4 there. The glb is made
// in memory by EncodeMotionFile, the bytes `mocapdb export KEY OUT.glb --unit cm` writes, and read
// with the reader's unit set back to centimetres.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/bvh_reader.h"
#include "mocapdb/motion_files.h"
#include "mocapdb/sample.h"
#include "mocapdb/scene_reader.h"
#include "motion/kinematics.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

struct RoundTripError {
  double position = 0.0;  // skeleton units
  double rotation = 0.0;  // radians
};

// The worst differences between `expected` and `got`, joints matched by name.
RoundTripError CompareRoundTrip(const Motion& expected, const Motion& got) {
  EXPECT_EQ(got.frame_count, expected.frame_count);
  // The glb's key times are on the nominal axis (spec/sampling.md 1.1), read back in float.
  EXPECT_NEAR(got.frame_time, NominalFrameTime(expected.frame_time), 1e-8);
  RoundTripError worst;
  const size_t n = expected.joint_count(), m = got.joint_count();
  std::vector<Vec3> want_p(n), have_p(m);
  std::vector<Quat> want_q(n), have_q(m);
  for (uint32_t f = 0; f < std::min(expected.frame_count, got.frame_count); ++f) {
    GlobalPose(expected, f, want_p, want_q);
    GlobalPose(got, f, have_p, have_q);
    for (size_t j = 0; j < n; ++j) {
      const int32_t g = got.skeleton->FindJoint(expected.skeleton->joint(j).name);
      if (g < 0) {
        ADD_FAILURE() << "joint " << expected.skeleton->joint(j).name << " is missing";
        return worst;
      }
      const Vec3& a = want_p[j];
      const Vec3& b = have_p[static_cast<size_t>(g)];
      worst.position = std::max(
          worst.position, std::hypot(double{a.x} - b.x, double{a.y} - b.y, double{a.z} - b.z));
      worst.rotation =
          std::max(worst.rotation,
                   static_cast<double>(GeodesicAngle(want_q[j], have_q[static_cast<size_t>(g)])));
    }
  }
  return worst;
}

Motion ThroughGlb(const Motion& motion, const std::string& name) {
  MotionFileOptions options;
  options.unit = "cm";
  auto glb = EncodeMotionFile(motion, MotionFileFormat::kGlb, options, name);
  EXPECT_TRUE(glb.ok()) << glb.status().ToString();
  if (!glb.ok()) return {};
  SceneReadOptions read;
  read.metres_per_unit = 0.01;
  read.source_name = name;
  auto scene = ReadScene(std::span(reinterpret_cast<const uint8_t*>(glb->data()), glb->size()),
                         ".glb", read);
  EXPECT_TRUE(scene.ok()) << scene.status().ToString();
  if (!scene.ok() || scene->size() != 1) return {};
  return std::move(scene->front().motion);
}

// Float32 rounding of positions about `size` units from the origin, through metres and back.
double RoundTripPositionBound(const Motion& motion) {
  const std::vector<Vec3> all = GlobalPositions(motion, {0, motion.frame_count});
  double size = 1.0;
  for (const Vec3& p : all)
    size = std::max({size, std::abs(double{p.x}), std::abs(double{p.y}), std::abs(double{p.z})});
  return 64 * size * 1.2e-7;  // a few ulps per joint along a chain
}

TEST(GlbRoundTrip, AGeneratedMotionComesBackFromTheScene) {
  const Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 240, 7);
  const Motion back = ThroughGlb(motion, "generated");
  const RoundTripError error = CompareRoundTrip(motion, back);
  EXPECT_LT(error.position, RoundTripPositionBound(motion));
  EXPECT_LT(error.rotation, 1e-6);
  RecordProperty("position_error", std::to_string(error.position));
  RecordProperty("rotation_error", std::to_string(error.rotation));
}

TEST(GlbRoundTrip, SharedCmuFilesComeBackFromTheScene) {
  MOCAPDB_REQUIRE_SHARED_DATA(data);
  for (const char* file : {"bvh/cmu-iclone/006/006_01.bvh", "bvh/cmu-iclone/002/002_01.bvh"}) {
    if (!std::filesystem::exists(data / file)) continue;
    auto bvh = ReadBvhFile((data / file).string());
    ASSERT_TRUE(bvh.ok()) << bvh.status().ToString();
    const Motion back = ThroughGlb(bvh->motion, file);
    const RoundTripError error = CompareRoundTrip(bvh->motion, back);
    EXPECT_LT(error.position, RoundTripPositionBound(bvh->motion)) << file;
    EXPECT_LT(error.rotation, 1e-4) << file;
    RecordProperty(std::string("position_error ") + file, std::to_string(error.position));
    RecordProperty(std::string("rotation_error ") + file, std::to_string(error.rotation));
  }
}

}  // namespace
}  // namespace mocapdb::testing
