// `mocapdb import` and ImportFiles with scene files: directories walked for .fbx, .gltf,
// .glb and .dae beside .bvh, one motion per animation keyed KEY#NAME, the reader's warnings
// printed and stored, each bad file reported by name while the rest is imported
// (spec/keys.md, spec/scene-import.md).
#include <filesystem>
#include <string>
#include <vector>

#include "mocapdb/bulk_importer.h"
#include "mocapdb/bvh_reader.h"
#include "mocapdb/scene_reader.h"
#include "tests/scene_import/collada_support.h"
#include "tests/scene_import/gltf_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

namespace fs = std::filesystem;

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

GltfScene Chain(const std::vector<std::string>& animations) {
  GltfScene scene;
  scene.nodes = {{"Hips", {1}, {0, 1, 0}}, {"Spine", {2}, {0, 0.5, 0}}, {"Head", {}, {0, 0.3, 0}}};
  scene.roots = {0};
  for (const std::string& name : animations) {
    scene.animations.push_back(
        {name, {{0, "translation", {0, 0.1f, 0.2f}, {0, 1, 0, 0.5f, 1, 0, 1, 1, 0}}}});
  }
  return scene;
}

// A tree of scene files and a BVH file: three good scene files (one of them with two
// animations), one with uneven keys (a warning), one that is no scene and one without
// animation.
void WriteTree(const fs::path& root) {
  fs::create_directories(root / "a");
  fs::create_directories(root / "b");
  WriteFileOrDie(root / "a/chain.glb", GlbBytes(Chain({"walk"})));
  WriteFileOrDie(root / "a/takes.GLTF", GltfText(Chain({"walk", "run"})));
  WriteFileOrDie(root / "b/chain.dae", ColladaChain());
  GltfScene uneven = Chain({"walk"});
  uneven.animations[0].channels[0].times = {0, 0.1f, 0.15f, 0.2f, 0.3f, 0.4f};
  uneven.animations[0].channels[0].values.assign(18, 1.0f);
  WriteFileOrDie(root / "b/uneven.gltf", GltfText(uneven));
  WriteFileOrDie(root / "b/broken.fbx", "Kaydara FBX Binary  \x00\x1a\x00 cut");
  WriteFileOrDie(root / "b/still.glb", GlbBytes(Chain({})));
  WriteFileOrDie(root / "b/notes.txt", "not a motion file");
}

TEST(SceneImportCommand, ImportsEverySceneFileAndAnimationAndReportsEachBadFile) {
#if defined(__SANITIZE_ADDRESS__)
  // The instrumented command forks each scene read from its parser threads, and a child of a
  // multi-threaded AddressSanitizer process can block on the sanitizer's allocator lock (it hung
  // past 600 s here); the Release build runs this test, and ImportFiles' scene tests run here.
  GTEST_SKIP() << "not under AddressSanitizer: its allocator is not fork-safe across threads";
#endif
  TempDir dir;
  WriteTree(dir / "tree");
  const std::string db = (dir / "db").string();
  CommandResult result = RunMocapdb({"import", db, (dir / "tree").string(), "--no-features"});
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_TRUE(Contains(result.out, "imported 5 motions")) << result.out;
  EXPECT_TRUE(Contains(result.err, "2 of 6 files failed")) << result.err;
  EXPECT_TRUE(Contains(result.err, (dir / "tree/b/broken.fbx").string() + ": Assimp: "))
      << result.err;
  EXPECT_TRUE(Contains(result.err, (dir / "tree/b/still.glb").string() + ": no animation"))
      << result.err;
  EXPECT_TRUE(Contains(
      result.err, "warning: " + (dir / "tree/b/uneven.gltf").string() + ": keys are not uniform"))
      << result.err;
  CommandResult list = RunMocapdb({"list", db});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_EQ(list.out,
            "a/chain\t3\t3\tfull\na/takes#run\t3\t3\tfull\na/takes#walk\t3\t3\tfull\n"
            "b/chain\t4\t3\tfull\nb/uneven\t5\t3\tfull\n");
  CommandResult info = RunMocapdb({"info", db, "b/uneven"});
  EXPECT_TRUE(Contains(info.out, "warnings: 1")) << info.out;
}

TEST(SceneImportCommand, UnitChoosesTheStoredPositionsUnit) {
  TempDir dir;
  WriteFileOrDie(dir / "chain.glb", GlbBytes(Chain({"walk"})));
  const std::string db = (dir / "db").string();
  CommandResult import =
      RunMocapdb({"import", db, (dir / "chain.glb").string(), "--unit", "cm", "--no-features"});
  ASSERT_EQ(import.exit_code, 0) << import.err;
  CommandResult exported = RunMocapdb({"export", db, "chain", (dir / "chain.bvh").string()});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  auto bvh = ReadBvhFile((dir / "chain.bvh").string());
  ASSERT_TRUE(bvh.ok()) << bvh.status().ToString();
  EXPECT_NEAR(bvh->motion.RootPosition(2).x, 100.0f, 1e-3);
  EXPECT_NEAR(bvh->motion.RootPosition(2).y, 100.0f, 1e-3);
  EXPECT_NEAR(bvh->motion.skeleton->joint(1).offset.y, 50.0f, 1e-3);
  CommandResult bad = RunMocapdb({"import", db, (dir / "chain.glb").string(), "--unit", "ly"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(Contains(bad.err, "--unit ly: expected m, cm, mm, in, ft or cmu")) << bad.err;
}

TEST(SceneImportCommand, ASceneFileAndABvhFileOfOneKeyCollide) {
  TempDir dir;
  WriteFileOrDie(dir / "walk.glb", GlbBytes(Chain({"walk"})));
  WriteFileOrDie(dir / "walk.bvh",
                 "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Zrotation Xrotation "
                 "Yrotation\n  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\nFrames: 1\n"
                 "Frame Time: 0.01\n1 2 3\n");
  CommandResult result = RunMocapdb({"import", (dir / "db").string(), dir.path().string()});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_TRUE(Contains(result.err, "key 'walk' of")) << result.err;
  EXPECT_FALSE(fs::exists(dir / "db"));
}

// The library's hook: ImportFiles reads only BVH itself and is handed the other readers.
TEST(SceneImportLibrary, ImportFilesStoresEveryMotionOfAFileUnderItsSuffix) {
  TempDir dir;
  WriteFileOrDie(dir / "takes.gltf", GltfText(Chain({"walk", "run"})));
  const std::string_view extensions[] = {".gltf"};
  InputSet inputs = CollectInputFiles({dir.path().string()}, extensions, {});
  ASSERT_EQ(inputs.files.size(), 1u);
  auto db = Database::Open((dir / "db").string(), {.read_only = false, .create_if_missing = true});
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  ImportOptions options;
  options.formats.push_back(
      {".gltf", [](const std::string& path) -> Result<std::vector<FileMotion>> {
         MOCAPDB_ASSIGN_OR_RETURN(std::vector<SceneMotion> read, ReadSceneFile(path));
         std::vector<FileMotion> motions;
         for (SceneMotion& m : read) motions.push_back({m.key_suffix, m.motion, m.warnings});
         return motions;
       }});
  for (bool replace : {false, true}) {
    options.replace = replace;
    auto report = ImportFiles(db->get(), inputs.files, options);
    ASSERT_TRUE(report.ok()) << report.status().ToString();
    if (!replace) {
      EXPECT_EQ(report->motions, 2u);
      EXPECT_EQ(report->frames, 6u);
      EXPECT_TRUE(report->failures.empty());
    } else {
      EXPECT_EQ(report->motions, 2u) << "both replaced";
    }
  }
  options.replace = false;
  auto again = ImportFiles(db->get(), inputs.files, options);
  ASSERT_TRUE(again.ok());
  ASSERT_EQ(again->failures.size(), 1u);
  EXPECT_TRUE(again->failures[0].status.message().starts_with("takes#walk: "))
      << again->failures[0].status.ToString();
  for (const char* key : {"takes#walk", "takes#run"}) {
    EXPECT_TRUE((*db)->Find(key).ok()) << key;
  }
  EXPECT_FALSE((*db)->Find("takes").ok()) << "a file of two animations has no motion of its own";
}

}  // namespace
}  // namespace mocapdb::testing
