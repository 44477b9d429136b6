// Hostile scene files: truncated, bit-flipped and crafted glTF, Collada and FBX give an error
// naming the file, never a crash, a hang or an unbounded allocation (spec/scene-import.md
// section 6). Run under the sanitizers in CI.
#include <sys/stat.h>

#include <filesystem>
#include <string>
#include <vector>

#include "mocapdb/scene_reader.h"
#include "tests/scene_import/collada_support.h"
#include "tests/scene_import/gltf_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

GltfScene Chain() {
  GltfScene scene;
  scene.nodes = {{"Hips", {1}, {0, 1, 0}}, {"Spine", {2}, {0, 0.5, 0}}, {"Head", {}, {0, 0.3, 0}}};
  scene.roots = {0};
  scene.animations.push_back(
      {"walk",
       {{0, "translation", {0, 0.1f, 0.2f}, {0, 1, 0, 0.5f, 1, 0, 1, 1, 0}},
        {1, "rotation", {0, 0.2f}, {0, 0, 0, 1, 0, 0, 0.7071068f, 0.7071068f}}}});
  return scene;
}

// The bytes read in memory as `name`: ok, or an error whose message starts with the name.
void ExpectOkOrNamedError(const std::string& bytes, const std::string& extension,
                          const std::string& name, size_t* errors) {
  SceneReadOptions options;
  options.source_name = name;
  auto read =
      ReadScene({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()}, extension, options);
  if (read.ok()) {
    for (const SceneMotion& motion : *read) {
      ASSERT_EQ(motion.motion.rotations.size(),
                size_t{motion.motion.frame_count} * motion.motion.joint_count());
    }
    return;
  }
  ++*errors;
  ASSERT_EQ(read.status().message().substr(0, name.size() + 2), name + ": ")
      << read.status().ToString();
}

void ExpectEveryCutFails(const std::string& bytes, const std::string& extension, size_t step) {
  size_t errors = 0;
  size_t cuts = 0;
  for (size_t length = 0; length < bytes.size(); length += step, ++cuts) {
    ExpectOkOrNamedError(bytes.substr(0, length), extension,
                         "cut-" + std::to_string(length) + extension, &errors);
  }
  // A cut may leave a shorter file that is still whole (text past the closing brace), but most
  // must be errors.
  EXPECT_GT(errors, cuts * 9 / 10);
}

void ExpectFlipsAreSafe(const std::string& bytes, const std::string& extension, size_t step) {
  size_t errors = 0;
  for (size_t at = 0; at < bytes.size(); at += step) {
    std::string flipped = bytes;
    flipped[at] = static_cast<char>(flipped[at] ^ 0x5A);
    ExpectOkOrNamedError(flipped, extension, "flip-" + std::to_string(at) + extension, &errors);
  }
}

TEST(SceneHostile, EveryTruncatedGlbAndGltfIsANamedError) {
  ExpectEveryCutFails(GlbBytes(Chain()), ".glb", 3);
  ExpectEveryCutFails(GltfText(Chain()), ".gltf", 23);
}

TEST(SceneHostile, FlippedBytesOfAGlbAreOkOrANamedError) {
  ExpectFlipsAreSafe(GlbBytes(Chain()), ".glb", 11);
}

TEST(SceneHostile, TruncatedAndFlippedColladaIsOkOrANamedError) {
  ExpectEveryCutFails(ColladaChain(), ".dae", 29);
  ExpectFlipsAreSafe(ColladaChain(), ".dae", 37);
}

TEST(SceneHostile, CraftedFbxIsANamedError) {
  size_t errors = 0;
  const std::string binary_header("Kaydara FBX Binary  \x00\x1a\x00", 23);
  for (const std::string& bytes :
       {std::string(), binary_header, binary_header + std::string("\xe8\x1c\x00\x00", 4),
        binary_header + std::string(64, '\xff'), std::string("; FBX 7.4.0 project file\n"),
        std::string("Objects: {\n Model: 1, \"Model::Hips\", \"LimbNode\" {\n"),
        std::string("FBXHeaderExtension: { FBXVersion: 7400 }\nObjects: {}\n"
                    "Connections: { C: \"OO\",1,0 }\nTakes: { Take: \"t\" { LocalTime: 0,-1 }}")}) {
    ExpectOkOrNamedError(bytes, ".fbx", "crafted.fbx", &errors);
  }
  EXPECT_EQ(errors, 7u);
}

// Each crafted glTF breaks one promise of the format.
TEST(SceneHostile, CraftedGltfIsANamedError) {
  std::vector<std::pair<std::string, GltfScene>> cases;
  {
    GltfScene scene = Chain();
    scene.nodes[2].children = {0};  // a cycle: the head is the hips' ancestor
    cases.push_back({"cycle", scene});
  }
  {
    GltfScene scene = Chain();
    scene.nodes[2].children = {7};  // no node 7
    cases.push_back({"child out of range", scene});
  }
  {
    GltfScene scene = Chain();
    scene.animations[0].channels[0].node = 9;
    cases.push_back({"channel of no node", scene});
  }
  {
    GltfScene scene = Chain();
    scene.animations[0].channels[0].times = {0, 1e-7f, 2e-7f, 1e6f};  // 1e13 frames
    scene.animations[0].channels[0].values.resize(12, 1.0f);
    cases.push_back({"tiny interval, long span", scene});
  }
  {
    GltfScene scene = Chain();
    scene.animations[0].channels[1].values = {0, 0, 0, 0, 0, 0, 0, 0};  // no rotation
    cases.push_back({"zero quaternion", scene});
  }
  {
    GltfScene scene = Chain();
    scene.nodes[0].scale = {0, 0, 0};  // a singular joint
    cases.push_back({"zero scale", scene});
  }
  {
    GltfScene scene = Chain();
    scene.nodes[0].scale = {1e20, 1e20, 1e20};  // float32 each, 3e39 m together at the head
    scene.nodes[1].scale = {1e20, 1e20, 1e20};
    cases.push_back({"beyond float32", scene});
  }
  {
    GltfScene scene = Chain();
    scene.skin_joints = {0, 1, 12};
    cases.push_back({"skin joint out of range", scene});
  }
  for (const auto& [what, scene] : cases) {
    SCOPED_TRACE(what);
    size_t errors = 0;
    ExpectOkOrNamedError(GlbBytes(scene), ".glb", "crafted.glb", &errors);
    EXPECT_EQ(errors, 1u) << what << " was read as a motion";
  }
}

// A sampler with fewer values than times: Assimp drops that channel (it reads no value past
// the output), so the file reads with the hips still.
TEST(SceneHostile, AShortSamplerOutputIsNotReadPastItsEnd) {
  GltfScene scene = Chain();
  scene.animations[0].channels[0].values.resize(3);
  const std::string glb = GlbBytes(scene);
  auto read = ReadScene({reinterpret_cast<const uint8_t*>(glb.data()), glb.size()}, ".glb");
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  const Motion& motion = read->front().motion;
  for (uint32_t f = 0; f < motion.frame_count; ++f) EXPECT_EQ(motion.RootPosition(f).x, 0.0f);
}

TEST(SceneHostile, CraftedNumbersInTheJsonAreANamedError) {
  const std::string text = GltfText(Chain());
  size_t errors = 0;
  for (auto [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"\"count\":3", "\"count\":3000000000"},
           {"\"byteOffset\":0", "\"byteOffset\":4294967290"},
           {"\"translation\":[0,1,0]", "\"translation\":[0,1e999,0]"},
           {"\"byteLength\":", "\"byteLength\":9"},
           {"\"nodes\":[0]", "\"nodes\":[-5]"}}) {
    std::string crafted = text;
    const size_t at = crafted.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    crafted.replace(at, from.size(), to);
    ExpectOkOrNamedError(crafted, ".gltf", "numbers.gltf", &errors);
  }
  EXPECT_GE(errors, 4u);
}

// A .gltf may name its buffers by relative path; Assimp opens them for us, and only inside
// the .gltf's own directory.
TEST(SceneHostile, BuffersOutsideTheFilesDirectoryAreNotRead) {
  TempDir dir;
  std::filesystem::create_directories(dir / "scenes");
  WriteFileOrDie(dir / "outside.bin", BinOf(Chain()));
  ASSERT_EQ(::mkfifo((dir / "scenes/fifo.bin").c_str(), 0600), 0);
  for (const std::string& uri : {std::string("../outside.bin"), (dir / "outside.bin").string(),
                                 std::string("fifo.bin"), std::string("/dev/zero")}) {
    SCOPED_TRACE(uri);
    WriteFileOrDie(dir / "scenes/escape.gltf", GltfText(Chain(), uri));
    auto read = ReadSceneFile((dir / "scenes/escape.gltf").string());
    ASSERT_FALSE(read.ok());
    EXPECT_TRUE(read.status().message().starts_with((dir / "scenes/escape.gltf").string() + ": "))
        << read.status().ToString();
  }
  WriteFileOrDie(dir / "scenes/inside.bin", BinOf(Chain()));
  WriteFileOrDie(dir / "scenes/inside.gltf", GltfText(Chain(), "inside.bin"));
  EXPECT_TRUE(ReadSceneFile((dir / "scenes/inside.gltf").string()).ok());
}

// Found by tests/fuzz/scene_reader_fuzz.cc: Debian's Assimp 5.2.5 reads through a null pointer
// on this glb (a few bits changed in an `assimp export` of a generated take).
TEST(SceneHostile, AGlbThatCrashesAssimpIsANamedError) {
  const std::string path = (TestDataDir() / "regressions/scene_reader_fuzz-null-read.glb").string();
  auto read = ReadSceneFile(path);
  ASSERT_FALSE(read.ok());
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer's own SEGV handler reports the crash in the child and exits with status 1.
  EXPECT_EQ(std::string(read.status().message()),
            path + ": the reading process failed (exit status 1)");
#else
  EXPECT_EQ(std::string(read.status().message()),
            path + ": Assimp crashed reading the file (signal 11, Segmentation fault)");
#endif
  const std::string bytes = ReadFileOrDie(path);
  SceneReadOptions in_process;
  in_process.isolate = false;
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH((void)ReadScene({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()},
                               ".glb", in_process),
               "")
      << "read in this process, the file crashes it: the child process is what keeps it alive";
}

TEST(SceneHostile, AFifoOrAMissingPathIsRefusedWithoutBlocking) {
  TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "pipe.glb").c_str(), 0600), 0);
  auto fifo = ReadSceneFile((dir / "pipe.glb").string());
  ASSERT_FALSE(fifo.ok());
  EXPECT_EQ(std::string(fifo.status().message()),
            (dir / "pipe.glb").string() + ": is a FIFO, not a regular file; not read");
  auto missing = ReadSceneFile((dir / "none.fbx").string());
  ASSERT_TRUE(missing.status().IsNotFound()) << missing.status().ToString();
}

}  // namespace
}  // namespace mocapdb::testing
