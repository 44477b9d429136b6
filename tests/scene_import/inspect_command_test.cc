// `mocapdb inspect` of scene files: every animation in turn as text, one with --animation,
// and --json only for one animation (its shape is the BVH file's, spec/cli.md).
#include <string>
#include <vector>

#include "tests/scene_import/gltf_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

GltfScene TwoTakes() {
  GltfScene scene;
  scene.nodes = {{"Hips", {1}, {0, 1, 0}}, {"Head", {}, {0, 0.8, 0}}};
  scene.roots = {0};
  for (const char* name : {"walk", "run"}) {
    scene.animations.push_back({name, {{0, "translation", {0, 0.5f}, {0, 1, 0, 1, 1, 0}}}});
  }
  return scene;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(SceneInspectCommand, PrintsEveryAnimationOrTheOneAsked) {
  TempDir dir;
  const std::string path = (dir / "takes.gltf").string();
  WriteFileOrDie(path, GltfText(TwoTakes()));
  CommandResult all = RunMocapdb({"inspect", path});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  EXPECT_TRUE(Contains(all.out, path + "#walk\nframes: 2\n")) << all.out;
  EXPECT_TRUE(Contains(all.out, path + "#run\nframes: 2\n")) << all.out;
  EXPECT_TRUE(Contains(all.out, "Hips  (0, 0, 0)  Xposition Yposition Zposition")) << all.out;

  CommandResult run = RunMocapdb({"inspect", path, "--animation", "run", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(run.out.starts_with("{\"frame_time\":0.5")) << run.out;

  CommandResult both = RunMocapdb({"inspect", path, "--json"});
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_TRUE(Contains(both.err, "holds 2 animations; choose one with --animation NAME"))
      << both.err;
  CommandResult missing = RunMocapdb({"inspect", path, "--animation", "jump"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_TRUE(Contains(missing.err, path + ": no animation 'jump' (the file holds walk, run)"))
      << missing.err;
}

TEST(SceneInspectCommand, AnimationIsAUsageErrorForBvh) {
  TempDir dir;
  WriteFileOrDie(dir / "one.bvh",
                 "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Zrotation Xrotation "
                 "Yrotation\n  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\nFrames: 1\n"
                 "Frame Time: 0.01\n1 2 3\n");
  CommandResult result = RunMocapdb({"inspect", (dir / "one.bvh").string(), "--animation", "x"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_TRUE(Contains(result.err, "--animation is for FBX, glTF and Collada files")) << result.err;
}

}  // namespace
}  // namespace mocapdb::testing
