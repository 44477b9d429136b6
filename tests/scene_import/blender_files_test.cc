// Files made by a real pipeline: Blender 3.4 reads shared CMU BVH files with its own BVH
// importer and writes them with its own FBX and glTF exporters (blender_convert.py); the scene
// reader gives back the BVH's world joint positions (spec/scene-import.md section 4: Blender
// takes one BVH unit as a metre, and the reader's default unit is the metre).
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mocapdb/bvh_reader.h"
#include "mocapdb/scene_reader.h"
#include "motion/kinematics.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

namespace fs = std::filesystem;

// Two takes of different subjects, lengths and motion (a walk, a dance).
const char* const kTakes[] = {"02_01", "05_06"};

std::string Quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

bool HaveBlender() { return std::system("command -v blender >/dev/null 2>&1") == 0; }

class BlenderFiles : public ::testing::Test {
 protected:
  // Blender's files are made once per content of blender_convert.py and kept in the temporary
  // directory: ctest runs every test in a process of its own, and Blender takes about 10 s
  // for the two takes. A run writes into a directory of its own and renames it into place, so
  // two test processes at once never see half a set.
  static void SetUpTestSuite() {
    auto data = SharedDataDir();
    if (!data || !HaveBlender()) return;
    const fs::path script = TestDataDir().parent_path() / "scene_import" / "blender_convert.py";
    const size_t version = std::hash<std::string>{}(ReadFileOrDie(script));
    out_ = fs::temp_directory_path() / ("mocapdb-blender-files-" + std::to_string(version));
    if (fs::exists(out_ / "done")) {
      blender_status_ = 0;
      return;
    }
    const fs::path work = out_.string() + ".tmp-" + std::to_string(::getpid());
    fs::create_directories(work);
    std::string command = "blender -b --factory-startup --python-exit-code 1 -P " +
                          Quote(script.string()) + " -- --z-up " + Quote(work.string());
    for (const char* take : kTakes) {
      command.append(" ").append(
          Quote((*data / "bvh/cmu-hahne" / (std::string(take) + ".bvh")).string()));
    }
    command.append(" >").append(Quote((work / "blender.log").string())).append(" 2>&1");
    blender_status_ = std::system(command.c_str());
    if (blender_status_ != 0) {
      out_ = work;  // kept for its log
      return;
    }
    WriteFileOrDie(work / "done", "");
    std::error_code error;
    fs::rename(work, out_, error);
    if (error) fs::remove_all(work);  // another process put its set in place first
  }

  void SetUp() override {
    if (!HaveBlender()) {
      GTEST_SKIP() << "blender is not installed (scripts/install-deps installs Debian's); the "
                      "Blender-made FBX and glb files are not tested";
    }
    MOCAPDB_REQUIRE_SHARED_DATA(data);
    data_ = data;
    ASSERT_EQ(blender_status_, 0) << "blender_convert.py failed:\n"
                                  << ReadFileOrDie(out_ / "blender.log");
  }

  // Every frame's world position of every BVH joint, against the joint of that name in the
  // motion read from Blender's file.
  void ExpectSamePositions(const char* take, const std::string& suffix) {
    SCOPED_TRACE(std::string(take) + suffix);
    auto bvh = ReadBvhFile((data_ / "bvh/cmu-hahne" / (std::string(take) + ".bvh")).string());
    ASSERT_TRUE(bvh.ok()) << bvh.status().ToString();
    auto scene = ReadSceneFile((out_ / (std::string(take) + suffix)).string());
    ASSERT_TRUE(scene.ok()) << scene.status().ToString();
    ASSERT_EQ(scene->size(), 1u);
    const SceneMotion& read = scene->front();
    EXPECT_EQ(read.key_suffix, "");
    EXPECT_TRUE(read.warnings.empty()) << read.warnings.front();
    const Motion& expected = bvh->motion;
    const Motion& got = read.motion;
    ASSERT_EQ(got.frame_count, expected.frame_count);
    // Blender keeps the BVH's rate as 120 frames per 1.00004 s (fps and fps_base).
    EXPECT_NEAR(got.frame_time, expected.frame_time, 1e-6);
    const std::vector<Vec3> want = GlobalPositions(expected, {0, expected.frame_count});
    const std::vector<Vec3> have = GlobalPositions(got, {0, got.frame_count});
    const size_t expected_joints = expected.joint_count();
    double worst = 0;
    for (size_t j = 0; j < expected_joints; ++j) {
      const std::string& name = expected.skeleton->joint(j).name;
      const int32_t g = got.skeleton->FindJoint(name);
      ASSERT_GE(g, 0) << "joint " << name << " is missing";
      for (uint32_t f = 0; f < expected.frame_count; ++f) {
        const Vec3& a = want[f * expected_joints + j];
        const Vec3& b = have[f * got.joint_count() + static_cast<size_t>(g)];
        const double error = std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                                       (a.z - b.z) * (a.z - b.z));
        worst = std::max(worst, error);
        ASSERT_LT(error, 1e-3) << name << " at frame " << f;
      }
    }
    RecordProperty("worst_error_" + std::string(take) + suffix, std::to_string(worst));
  }

  static fs::path out_;
  static int blender_status_;
  fs::path data_;
};

fs::path BlenderFiles::out_;
int BlenderFiles::blender_status_ = -1;

TEST_F(BlenderFiles, FbxMatchesTheBvh) {
  for (const char* take : kTakes) ExpectSamePositions(take, ".fbx");
}

TEST_F(BlenderFiles, GlbMatchesTheBvh) {
  for (const char* take : kTakes) ExpectSamePositions(take, ".glb");
}

// Blender's own Collada exporter: Z-up in the file, Assimp turns it Y-up at its root node.
TEST_F(BlenderFiles, ColladaMatchesTheBvh) {
  for (const char* take : kTakes) ExpectSamePositions(take, ".dae");
}

// Exported Z-up (+Y forward): the FBX axis metadata brings it back to Y-up.
TEST_F(BlenderFiles, ZUpFbxMatchesTheBvh) {
  for (const char* take : kTakes) ExpectSamePositions(take, "-zup.fbx");
}

// The unit in the file's UnitScaleFactor (100 centimetres) instead of an armature scale of 100:
// the FBX unit rule gives the same metres.
TEST_F(BlenderFiles, UnitScaleFactorFbxMatchesTheBvh) {
  for (const char* take : kTakes) ExpectSamePositions(take, "-units.fbx");
}

// Only the joints move: the root carries the position, the other joints rotations alone.
TEST_F(BlenderFiles, OnlyTheRootIsTranslatedAndTheArmatureIsNotAJoint) {
  auto scene = ReadSceneFile((out_ / "02_01.fbx").string());
  ASSERT_TRUE(scene.ok()) << scene.status().ToString();
  const Skeleton& skeleton = *scene->front().motion.skeleton;
  EXPECT_EQ(skeleton.joint(0).name, "Hips");
  EXPECT_EQ(skeleton.joint_count(), 31u);
  ASSERT_EQ(skeleton.translated_joints().size(), 1u);
  EXPECT_EQ(skeleton.translated_joints()[0], 0u);
}

// Real files cut and damaged: an error naming the file, or motions that hold together.
TEST_F(BlenderFiles, CutAndFlippedFilesAreNamedErrorsNotCrashes) {
  for (const char* name : {"02_01.fbx", "02_01.glb"}) {
    const std::string bytes = ReadFileOrDie(out_ / name);
    const std::string extension = fs::path(name).extension().string();
    for (int i = 1; i <= 24; ++i) {
      std::string cut = bytes.substr(0, bytes.size() * i / 25);
      std::string flipped = bytes;
      flipped[bytes.size() * i / 25] ^= 0x5A;
      for (const std::string* damaged : {&cut, &flipped}) {
        SceneReadOptions options;
        options.source_name = "damaged-" + std::string(name);
        auto read = ReadScene({reinterpret_cast<const uint8_t*>(damaged->data()), damaged->size()},
                              extension, options);
        if (read.ok()) {
          for (const SceneMotion& motion : *read) {
            ASSERT_EQ(motion.motion.rotations.size(),
                      size_t{motion.motion.frame_count} * motion.motion.joint_count());
          }
          continue;
        }
        EXPECT_TRUE(read.status().message().starts_with(options.source_name + ": "))
            << read.status().ToString();
      }
      EXPECT_FALSE(
          ReadScene({reinterpret_cast<const uint8_t*>(cut.data()), cut.size()}, extension).ok())
          << name << " cut to " << cut.size() << " bytes was read";
    }
  }
}

}  // namespace
}  // namespace mocapdb::testing
