// The glTF writer (spec/interchange.md section 3): what the document holds, and
// every file written here passes the Khronos glTF Validator.
#include "interchange/gltf_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mocapdb/bvh_reader.h"
#include "mocapdb/kinematics.h"
#include "mocapdb/motion_files.h"
#include "tests/interchange/gltf_validator_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

using Json = nlohmann::json;

Motion ReadOrDie(const std::string& text) {
  auto document = ReadBvh(text);
  EXPECT_TRUE(document.ok()) << document.status().ToString();
  return document.ok() ? document->motion : Motion{};
}

// Odd but legal: a forest, a translated non-root joint, a joint that never
// turns, names with a space, a quote and non-ASCII, centimetres.
constexpr const char* kOddRig =
    "HIERARCHY\n"
    "ROOT Hips\n{\n  OFFSET 0 90 0\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
    "  JOINT \"Spine\" two\n  {\n    OFFSET 0 20 0\n"
    "    CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "    End Site\n    {\n      OFFSET 0 60 0\n    }\n  }\n"
    "  JOINT Bein\xc3\xa9\n  {\n    OFFSET 10 -45 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "    End Site\n    {\n      OFFSET 0 -45 0\n    }\n  }\n}\n"
    "ROOT Prop\n{\n  OFFSET 50 0 0\n  CHANNELS 3 Xposition Yposition Zposition\n"
    "  End Site tip\n  {\n    OFFSET 0 10 0\n  }\n}\n"
    "MOTION\nFrames: 3\nFrame Time: 0.04\n"
    "0 90 0 0 0 0  0 20 0 10 0 0  0 0 0  50 0 0\n"
    "1 91 0 5 0 0  0 21 0 20 0 0  0 0 0  50 1 0\n"
    "2 92 0 10 0 0 0 22 0 30 0 0  0 0 0  50 2 0\n";

Json DocumentOf(const Motion& motion, const MotionFileOptions& options, double scale) {
  interchange::AppliedUnit unit{scale, "cm", 1.0};
  auto document = interchange::EncodeGltf(motion, options, unit, "");
  EXPECT_TRUE(document.ok()) << document.status().ToString();
  return document.ok() ? Json::parse(document->json) : Json{};
}

TEST(GltfWriter, NodesSkinAndAnimationFollowTheSkeleton) {
  const Motion motion = ReadOrDie(kOddRig);
  MotionFileOptions options;
  options.source = "odd";
  const Json gltf = DocumentOf(motion, options, 0.01);
  ASSERT_EQ(gltf["nodes"].size(), 4u + 3u + 1u) << "4 joints, 3 End Sites, the forest's root";
  EXPECT_EQ(gltf["nodes"][1]["name"], "\"Spine\" two");
  EXPECT_EQ(gltf["nodes"][2]["name"], "Bein\xc3\xa9");
  EXPECT_EQ(gltf["nodes"][4]["name"], "\"Spine\" two_end");
  EXPECT_EQ(gltf["nodes"][6]["name"], "tip");
  EXPECT_EQ(gltf["nodes"][0]["children"], Json::array({1, 2}));
  EXPECT_EQ(gltf["nodes"][7]["children"], Json::array({0, 3})) << "the forest's two roots";
  EXPECT_EQ(gltf["scenes"][0]["nodes"], Json::array({7}));
  EXPECT_EQ(gltf["skins"][0]["joints"], Json::array({0, 1, 2, 3}));
  EXPECT_EQ(gltf["skins"][0]["skeleton"], 7) << "a skin's joints need a common root";
  const Json& ibm = gltf["accessors"][gltf["skins"][0]["inverseBindMatrices"].get<int>()];
  EXPECT_EQ(ibm["count"], 4);
  EXPECT_EQ(ibm["type"], "MAT4");
  // Metres: the root's frame-0 translation (0, 90, 0) cm.
  EXPECT_NEAR(gltf["nodes"][0]["translation"][1].get<double>(), 0.9, 1e-7);
  const Json& animation = gltf["animations"][0];
  EXPECT_EQ(animation["name"], "odd");
  std::vector<std::pair<int, std::string>> channels;
  for (const Json& channel : animation["channels"]) {
    channels.emplace_back(channel["target"]["node"], channel["target"]["path"]);
    EXPECT_EQ(animation["samplers"][channel["sampler"].get<int>()]["interpolation"], "LINEAR");
  }
  // Bein never turns: no channel, its rotation once on the node (identity: omitted).
  const std::vector<std::pair<int, std::string>> expected = {
      {0, "rotation"}, {1, "rotation"}, {0, "translation"}, {1, "translation"}, {3, "translation"}};
  EXPECT_EQ(channels, expected);
  EXPECT_FALSE(gltf["nodes"][2].contains("rotation"));
  const Json& input = gltf["accessors"][animation["samplers"][0]["input"].get<int>()];
  EXPECT_EQ(input["count"], 3);
  EXPECT_NEAR(input["max"][0].get<double>(), 0.08, 1e-7);
  const Json& extras = gltf["asset"]["extras"]["mocapdb"];
  EXPECT_EQ(extras["source"], "odd");
  EXPECT_EQ(extras["frame_time"], 0.04);
  EXPECT_EQ(extras["unit"], "cm");
  EXPECT_EQ(extras["metres_per_unit"], 0.01);
}

// Every shared rig, in both containers, with and without the mesh, and the
// odd rig, one frame and a zero frame time: each passes the validator.
TEST(GltfWriter, EveryFileWrittenPassesTheKhronosValidator) {
  TempDir dir;
  std::vector<std::filesystem::path> written;
  auto write = [&](const Motion& motion, const std::string& name, MotionFileOptions options) {
    const std::filesystem::path path = dir / name;
    const Status status =
        WriteMotionFile(motion, *FormatOfPath(path.string()), path.string(), options, {});
    ASSERT_TRUE(status.ok()) << name << ": " << status.ToString();
    written.push_back(path);
  };
  const Motion odd = ReadOrDie(kOddRig);
  MotionFileOptions cm;
  cm.unit = "cm";
  write(odd, "odd.glb", cm);
  cm.mesh = true;
  write(odd, "odd with spaces %.gltf", cm);
  write(odd.Slice({1, 2}), "one frame.glb", cm);
  Motion timeless = odd;
  timeless.frame_time = 0;
  write(timeless, "timeless.glb", cm);
  if (auto data = SharedDataDir()) {
    for (const char* name :
         {"cmu-hahne/02_01.bvh", "cmu-iclone/006/006_01.bvh", "dialects/pymo_walk.bvh",
          "dialects/freebvh.bvh", "dialects/mocapbank_crlf_tabs.bvh"}) {
      auto document = ReadBvhFile((*data / "bvh" / name).string());
      ASSERT_TRUE(document.ok()) << document.status().ToString();
      MotionFileOptions options;
      options.scale = 0.01;
      const std::string stem = std::filesystem::path(name).stem().string();
      write(document->motion, stem + ".glb", options);
      options.mesh = true;
      write(document->motion, stem + "_mesh.gltf", options);
    }
  }
  MOCAPDB_EXPECT_VALID_GLTF(written);
}

TEST(GltfWriter, GlbChunksAreAlignedAndSized) {
  const Motion motion = ReadOrDie(kOddRig);
  interchange::AppliedUnit unit{0.01, "cm", 1.0};
  auto document = interchange::EncodeGltf(motion, {}, unit, "");
  ASSERT_TRUE(document.ok());
  auto glb = interchange::PackGlb(*document);
  ASSERT_TRUE(glb.ok());
  auto u32 = [&](size_t at) {
    uint32_t value;
    std::memcpy(&value, glb->data() + at, 4);
    return value;
  };
  EXPECT_EQ(glb->substr(0, 4), "glTF");
  EXPECT_EQ(u32(4), 2u);
  EXPECT_EQ(u32(8), glb->size());
  const uint32_t json_length = u32(12);
  EXPECT_EQ(json_length % 4, 0u);
  EXPECT_EQ(glb->substr(16, 4), "JSON");
  EXPECT_EQ(u32(20 + json_length) % 4, 0u);
  EXPECT_EQ(glb->substr(24 + json_length, 4), std::string("BIN\0", 4));
  EXPECT_EQ(28 + json_length + u32(20 + json_length), glb->size());
}

}  // namespace
}  // namespace mocapdb::testing
