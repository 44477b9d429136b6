// The scene reader on small glTF files whose joint positions are known by hand
// (spec/scene-import.md sections 2 to 5).
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "mocapdb/scene_reader.h"
#include "motion/kinematics.h"
#include "tests/scene_import/gltf_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

namespace fs = std::filesystem;

// Hips (1 m up) -> Spine (0.5 m above) -> Head (0.3 m above). Over 0.3 s at 10 frames a
// second the hips move 1 m along x and the spine turns 90 degrees about z.
GltfScene Chain() {
  GltfScene scene;
  scene.nodes = {{"Hips", {1}, {0, 1, 0}}, {"Spine", {2}, {0, 0.5, 0}}, {"Head", {}, {0, 0.3, 0}}};
  scene.roots = {0};
  GltfAnimation walk{"walk", {}};
  walk.channels.push_back(
      {0, "translation", {0, 0.1f, 0.2f, 0.3f}, {0, 1, 0, 0.25f, 1, 0, 0.5f, 1, 0, 1, 1, 0}});
  GltfChannel turn{1, "rotation", {0, 0.1f, 0.2f, 0.3f}, {}};
  for (double degrees : {0.0, 30.0, 60.0, 90.0}) {
    for (double c : AxisAngle(0, 0, 1, degrees)) turn.values.push_back(static_cast<float>(c));
  }
  walk.channels.push_back(turn);
  scene.animations.push_back(walk);
  return scene;
}

Result<std::vector<SceneMotion>> ReadText(const TempDir& dir, const std::string& name,
                                          const std::string& text, SceneReadOptions options = {}) {
  WriteFileOrDie(dir / name, text);
  return ReadSceneFile((dir / name).string(), options);
}

Vec3 PositionOf(const Motion& motion, uint32_t frame, const std::string& joint) {
  const std::vector<Vec3> positions = GlobalPositions(motion, {frame, frame + 1});
  return positions[static_cast<size_t>(motion.skeleton->FindJoint(joint))];
}

void ExpectNear(const Vec3& got, double x, double y, double z, double tolerance = 1e-5) {
  EXPECT_NEAR(got.x, x, tolerance);
  EXPECT_NEAR(got.y, y, tolerance);
  EXPECT_NEAR(got.z, z, tolerance);
}

TEST(GltfReader, WorldPositionsAreTheFilesAtEveryFrame) {
  TempDir dir;
  auto read = ReadText(dir, "chain.gltf", GltfText(Chain()));
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  ASSERT_EQ(read->size(), 1u);
  const SceneMotion& scene = read->front();
  EXPECT_EQ(scene.name, "walk");
  EXPECT_EQ(scene.key_suffix, "") << "one animation: the path's key alone";
  EXPECT_TRUE(scene.warnings.empty());
  const Motion& motion = scene.motion;
  ASSERT_EQ(motion.frame_count, 4u);
  EXPECT_NEAR(motion.frame_time, 0.1, 1e-6);
  ASSERT_EQ(motion.joint_count(), 3u);
  EXPECT_EQ(motion.skeleton->joint(1).parent, 0);
  EXPECT_EQ(motion.skeleton->joint(2).parent, 1);
  ExpectNear(PositionOf(motion, 0, "Head"), 0, 1.8, 0);
  // Frame 3: hips at (1, 1, 0), spine at (1, 1.5, 0) turned 90 degrees: the head 0.3 m to -x.
  ExpectNear(PositionOf(motion, 3, "Spine"), 1, 1.5, 0);
  ExpectNear(PositionOf(motion, 3, "Head"), 0.7, 1.5, 0);
  // Frame 1: 30 degrees.
  ExpectNear(PositionOf(motion, 1, "Head"), 0.25 - 0.3 * std::sin(M_PI / 6),
             1.5 + 0.3 * std::cos(M_PI / 6), 0);
}

TEST(GltfReader, TheUnitAskedScalesPositionsNotRotations) {
  TempDir dir;
  SceneReadOptions centimetres;
  centimetres.metres_per_unit = 0.01;
  auto read = ReadText(dir, "chain.gltf", GltfText(Chain()), centimetres);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  ExpectNear(PositionOf(read->front().motion, 3, "Head"), 70, 150, 0, 1e-3);
}

TEST(GltfReader, OnlyTheRootAndMovingJointsHavePositionChannels) {
  GltfScene scene = Chain();
  // The head slides up 0.1 m along its parent's y over the take.
  scene.animations[0].channels.push_back({2, "translation", {0, 0.3f}, {0, 0.3f, 0, 0, 0.4f, 0}});
  TempDir dir;
  auto read = ReadText(dir, "slide.gltf", GltfText(scene));
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  const Skeleton& skeleton = *read->front().motion.skeleton;
  ASSERT_EQ(skeleton.translated_joints().size(), 2u);
  EXPECT_EQ(skeleton.joint(skeleton.translated_joints()[0]).name, "Hips");
  EXPECT_EQ(skeleton.joint(skeleton.translated_joints()[1]).name, "Head");
  EXPECT_EQ(skeleton.joint(1).translation_slot, -1) << "the spine's offset does not move";
  EXPECT_NEAR(skeleton.joint(1).offset.y, 0.5, 1e-6);
  ExpectNear(PositionOf(read->front().motion, 3, "Head"), 0.6, 1.5, 0);
}

TEST(GltfReader, SeveralAnimationsAreOneMotionEachKeyedByName) {
  GltfScene scene = Chain();
  scene.animations.push_back(scene.animations[0]);
  scene.animations[1].name = "run";
  scene.animations.push_back(scene.animations[0]);
  scene.animations[2].name = "";
  TempDir dir;
  auto read = ReadText(dir, "takes.gltf", GltfText(scene));
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  ASSERT_EQ(read->size(), 3u);
  EXPECT_EQ((*read)[0].key_suffix, "#walk");
  EXPECT_EQ((*read)[1].key_suffix, "#run");
  EXPECT_EQ((*read)[2].key_suffix, "#2") << "no name: the animation's index";
  scene.animations[2].name = "walk";
  auto shared = ReadText(dir, "shared.gltf", GltfText(scene));
  ASSERT_TRUE(shared.ok()) << shared.status().ToString();
  EXPECT_EQ((*shared)[0].key_suffix, "#0") << "a name two animations share: the index";
  EXPECT_EQ((*shared)[1].key_suffix, "#run");
  EXPECT_EQ((*shared)[2].key_suffix, "#2");
}

TEST(GltfReader, NonUniformKeysAreResampledBySlerpWithAWarning) {
  GltfScene scene = Chain();
  // The hips keyed every 0.1 s over 0.5 s plus once at 0.25 s; the spine at 0 and 0.3 s only.
  GltfChannel& move = scene.animations[0].channels[0];
  move.times = {0, 0.1f, 0.2f, 0.25f, 0.3f, 0.4f, 0.5f};
  move.values = {0, 1, 0, 0.25f, 1, 0, 0.5f, 1, 0, 0.6f, 1, 0, 1, 1, 0, 1, 1, 0, 1, 1, 0};
  GltfChannel& turn = scene.animations[0].channels[1];
  turn.times = {0, 0.3f};
  turn.values.clear();
  for (double degrees : {0.0, 90.0}) {
    for (double c : AxisAngle(0, 0, 1, degrees)) turn.values.push_back(static_cast<float>(c));
  }
  TempDir dir;
  auto read = ReadText(dir, "uneven.gltf", GltfText(scene));
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  const SceneMotion& motion = read->front();
  ASSERT_EQ(motion.motion.frame_count, 6u);
  EXPECT_NEAR(motion.motion.frame_time, 0.1, 1e-6);
  ASSERT_EQ(motion.warnings.size(), 1u);
  EXPECT_NE(motion.warnings[0].find("uneven.gltf: keys are not uniform (1 of 7 key times off"),
            std::string::npos)
      << motion.warnings[0];
  // 0.1 s is a third of the way from 0 to 90 degrees: slerp gives 30 exactly (a normalised
  // lerp of the quaternions would give 27.6).
  const Quat spine = motion.motion.rotation(1, 1);
  EXPECT_NEAR(2 * std::atan2(std::hypot(spine.x, spine.y, spine.z), spine.w) * 180 / M_PI, 30,
              1e-3);
  ExpectNear(PositionOf(motion.motion, 2, "Hips"), 0.5, 1, 0);
  ExpectNear(PositionOf(motion.motion, 3, "Hips"), 1, 1, 0);
}

// An armature node above the hips, 2 m along z, turned 90 degrees about y, scaled by 10: a
// file in decimetres.
GltfScene UnderAnArmature() {
  GltfScene scene = Chain();
  for (GltfNode& node : scene.nodes) {
    for (int& child : node.children) ++child;
  }
  for (GltfAnimation& animation : scene.animations) {
    for (GltfChannel& channel : animation.channels) ++channel.node;
  }
  scene.nodes.insert(scene.nodes.begin(),
                     GltfNode{"Armature", {1}, {0, 0, 2}, AxisAngle(0, 1, 0, 90), {10, 10, 10}});
  return scene;
}

TEST(GltfReader, NodesAboveTheSkeletonAreFoldedIn) {
  TempDir dir;
  auto read = ReadText(dir, "armature.gltf", GltfText(UnderAnArmature()));
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  const Motion& motion = read->front().motion;
  EXPECT_EQ(motion.joint_count(), 3u) << "the armature has no channel: not a joint";
  EXPECT_EQ(motion.skeleton->joint(0).name, "Hips");
  // Frame 0: the head 18 up; frame 3: the hips 10 along the armature's x, which is -z.
  ExpectNear(PositionOf(motion, 0, "Head"), 0, 18, 2, 1e-4);
  ExpectNear(PositionOf(motion, 3, "Hips"), 0, 10, 2 - 10, 1e-4);
  ExpectNear(PositionOf(motion, 3, "Head"), 0, 15, 2 - 7, 1e-4);
}

TEST(GltfReader, StillNodesBelowAnAnimatedOneAreJoints) {
  GltfScene scene = Chain();
  scene.animations[0].channels.pop_back();  // only the hips move
  TempDir dir;
  auto read = ReadText(dir, "hips.gltf", GltfText(scene));
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  const Motion& motion = read->front().motion;
  ASSERT_EQ(motion.joint_count(), 3u);
  ExpectNear(PositionOf(motion, 3, "Head"), 1, 1.8, 0);
}

TEST(GltfReader, TheSkinsJointsAreTheSkeleton) {
  GltfScene scene = UnderAnArmature();
  scene.skin_joints = {0, 1, 2, 3};
  TempDir dir;
  auto read = ReadText(dir, "skinned.gltf", GltfText(scene));
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  const Motion& motion = read->front().motion;
  ASSERT_EQ(motion.joint_count(), 4u) << "a skin joint without a channel is a joint";
  EXPECT_EQ(motion.skeleton->joint(0).name, "Armature");
  ExpectNear(PositionOf(motion, 0, "Armature"), 0, 0, 2, 1e-4);
  ExpectNear(PositionOf(motion, 3, "Head"), 0, 15, 2 - 7, 1e-4);
}

TEST(GltfReader, AFileWithoutAnimationIsAnErrorNamingIt) {
  GltfScene scene = Chain();
  scene.animations.clear();
  TempDir dir;
  auto read = ReadText(dir, "still.gltf", GltfText(scene));
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(std::string(read.status().message()),
            (dir / "still.gltf").string() +
                ": no animation (a skeleton or a mesh without motion is not a motion)");
}

TEST(GltfReader, GlbAndExternalBuffersReadTheSame) {
  TempDir dir;
  WriteFileOrDie(dir / "chain.glb", GlbBytes(Chain()));
  WriteFileOrDie(dir / "chain.bin", BinOf(Chain()));
  WriteFileOrDie(dir / "split.gltf", GltfText(Chain(), "chain.bin"));
  for (const char* name : {"chain.glb", "split.gltf"}) {
    auto read = ReadSceneFile((dir / name).string());
    ASSERT_TRUE(read.ok()) << name << ": " << read.status().ToString();
    ExpectNear(PositionOf(read->front().motion, 3, "Head"), 0.7, 1.5, 0);
  }
  const std::string glb = GlbBytes(Chain());
  auto memory = ReadScene({reinterpret_cast<const uint8_t*>(glb.data()), glb.size()}, ".glb");
  ASSERT_TRUE(memory.ok()) << memory.status().ToString();
  ExpectNear(PositionOf(memory->front().motion, 3, "Head"), 0.7, 1.5, 0);
}

}  // namespace
}  // namespace mocapdb::testing
