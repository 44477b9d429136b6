// Collada in: a crafted .dae (this test writes it) in centimetres and Z-up, with a
// translation and a rotation animated, whose joint positions are known by hand. Blender 3.4
// can write Collada, but these few lines state the unit and the up axis outright, and the
// test needs no Blender (spec/scene-import.md section 7).
#include <cmath>
#include <string>
#include <vector>

#include "mocapdb/scene_reader.h"
#include "motion/kinematics.h"
#include "tests/scene_import/collada_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

Vec3 PositionOf(const Motion& motion, uint32_t frame, const std::string& joint) {
  const std::vector<Vec3> positions = GlobalPositions(motion, {frame, frame + 1});
  return positions[static_cast<size_t>(motion.skeleton->FindJoint(joint))];
}

void ExpectNear(const Vec3& got, double x, double y, double z) {
  EXPECT_NEAR(got.x, x, 1e-5);
  EXPECT_NEAR(got.y, y, 1e-5);
  EXPECT_NEAR(got.z, z, 1e-5);
}

TEST(ColladaReader, UnitAndUpAxisBecomeMetresYUp) {
  TempDir dir;
  WriteFileOrDie(dir / "chain.dae", ColladaChain());
  auto read = ReadSceneFile((dir / "chain.dae").string());
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  ASSERT_EQ(read->size(), 1u);
  const Motion& motion = read->front().motion;
  EXPECT_TRUE(read->front().warnings.empty()) << read->front().warnings.front();
  ASSERT_EQ(motion.joint_count(), 3u) << "Assimp's placeholder mesh is not a skin";
  EXPECT_EQ(motion.skeleton->joint(0).name, "Hips");
  ASSERT_EQ(motion.frame_count, 4u);
  EXPECT_NEAR(motion.frame_time, 0.1, 1e-6);
  // File (x, y, z) in cm, Z up, is mocapdb (x, z, -y) in m.
  ExpectNear(PositionOf(motion, 0, "Head"), 0, 1.8, 0);
  // Frame 3: the hips 1 m along x, the spine turned 90 degrees about x: the head's 30 cm up
  // (file z) turn to file -y, mocapdb +z.
  ExpectNear(PositionOf(motion, 3, "Head"), 1, 1.5, 0.3);
  ExpectNear(PositionOf(motion, 1, "Head"), 1.0 / 3, 1.5 + 0.3 * std::cos(M_PI / 6),
             0.3 * std::sin(M_PI / 6));
}

}  // namespace
}  // namespace mocapdb::testing
