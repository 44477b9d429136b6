// export, convert and get --positions through the real `mocapdb` binary: the
// writer by extension or --format, the output-file rules for every format, and
// directory trees converted with their relative paths.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/bvh_writer.h"
#include "mocapdb/database.h"
#include "mocapdb/kinematics.h"
#include "tests/interchange/gltf_validator_support.h"
#include "tests/test_support.h"

namespace mocapdb::testing {
namespace {

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A database with one generated CMU-like motion `walk` (the classic CMU rig's
// units, 24 tall: glTF needs --unit cmu).
struct Fixture {
  TempDir dir;
  std::string bvh = (dir / "walk.bvh").string();
  std::string db = (dir / "db.mocap").string();
  Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 40, 5);
  Fixture() {
    EXPECT_TRUE(WriteBvhFile(motion, bvh).ok());
    EXPECT_EQ(RunMocapdb({"import", db, bvh}).exit_code, 0);
  }
};

TEST(ExportCommand, AnUnknownExtensionIsAUsageErrorListingTheFormatsAndWritesNothing) {
  Fixture f;
  const std::string out = (f.dir / "walk.fbx").string();
  CommandResult result = RunMocapdb({"export", f.db, "walk", out});
  EXPECT_EQ(result.exit_code, 2) << result.out << result.err;
  EXPECT_TRUE(Contains(result.err, "bvh, gltf, glb, npz, csv")) << result.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << "BVH text must not land under another name";
  // --format names the format whatever the extension.
  result = RunMocapdb({"export", f.db, "walk", out, "--format", "bvh"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(ReadFileOrDie(out).substr(0, 9), "HIERARCHY");
}

TEST(ExportCommand, AnOptionForAnotherFormatIsAUsageError) {
  Fixture f;
  for (const std::vector<std::string>& extra : {std::vector<std::string>{"w.bvh", "--unit", "cm"},
                                                {"w.csv", "--mesh"},
                                                {"w.glb", "--csv", "rotations", "--unit", "cmu"},
                                                {"w.csv", "--positions"}}) {
    std::vector<std::string> argv = {"export", f.db, "walk", (f.dir / extra[0]).string()};
    argv.insert(argv.end(), extra.begin() + 1, extra.end());
    CommandResult result = RunMocapdb(argv);
    EXPECT_EQ(result.exit_code, 2) << extra[0] << " " << extra[1] << ": " << result.err;
    EXPECT_FALSE(std::filesystem::exists(f.dir / extra[0]));
  }
}

TEST(ExportCommand, EachExtensionGetsItsWriter) {
  Fixture f;
  for (const char* name : {"w.bvh", "w.gltf", "w.glb", "w.npz", "w.CSV"}) {
    SCOPED_TRACE(name);
    std::vector<std::string> argv = {"export", f.db, "walk", (f.dir / name).string()};
    if (Contains(name, ".gl")) argv.insert(argv.end(), {"--unit", "cmu"});
    CommandResult result = RunMocapdb(argv);
    ASSERT_EQ(result.exit_code, 0) << result.err;
  }
  EXPECT_EQ(ReadFileOrDie(f.dir / "w.bvh").substr(0, 9), "HIERARCHY");
  EXPECT_EQ(ReadFileOrDie(f.dir / "w.glb").substr(0, 4), "glTF");
  EXPECT_EQ(ReadFileOrDie(f.dir / "w.npz").substr(0, 4), std::string("PK\3\4", 4));
  EXPECT_EQ(ReadFileOrDie(f.dir / "w.CSV").substr(0, 16), "frame,time,Hips.");
  const nlohmann::json gltf = nlohmann::json::parse(ReadFileOrDie(f.dir / "w.gltf"));
  EXPECT_EQ(gltf["buffers"][0]["uri"], "w.bin");
  EXPECT_EQ(gltf["asset"]["extras"]["mocapdb"]["unit"], "cmu");
  CommandResult undetected = RunMocapdb({"export", f.db, "walk", (f.dir / "u.glb").string()});
  EXPECT_EQ(undetected.exit_code, 1);
  EXPECT_TRUE(Contains(undetected.err, "cannot tell the unit")) << undetected.err;
  EXPECT_FALSE(std::filesystem::exists(f.dir / "u.glb"));
  EXPECT_TRUE(std::filesystem::exists(f.dir / "w.bin"));
  MOCAPDB_EXPECT_VALID_GLTF(
      (std::vector<std::filesystem::path>{f.dir / "w.gltf", f.dir / "w.glb"}));
}

TEST(ExportCommand, TheOutputFileRulesHoldForEveryFormat) {
  Fixture f;
  for (const char* name : {"x.gltf", "x.glb", "x.npz", "x.csv"}) {
    SCOPED_TRACE(name);
    const std::filesystem::path out = f.dir / name;
    WriteFileOrDie(out, "keep");
    CommandResult refused = RunMocapdb({"export", f.db, "walk", out.string(), "--scale", "0.05"});
    EXPECT_EQ(refused.exit_code, 1);
    EXPECT_EQ(ReadFileOrDie(out), "keep") << "replaced only with --force";
    EXPECT_EQ(
        RunMocapdb({"export", f.db, "walk", out.string(), "--force", "--scale", "0.05"}).exit_code,
        0);
    EXPECT_NE(ReadFileOrDie(out), "keep");
    const std::filesystem::path fifo = f.dir / (std::string("fifo_") + name);
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    CommandResult device =
        RunMocapdb({"export", f.db, "walk", fifo.string(), "--force", "--scale", "0.05"});
    EXPECT_EQ(device.exit_code, 1);
    EXPECT_TRUE(Contains(device.err, "FIFO") || Contains(device.err, "fifo")) << device.err;
  }
  // A .gltf whose .bin exists is refused before either is written.
  WriteFileOrDie(f.dir / "y.bin", "keep");
  EXPECT_EQ(
      RunMocapdb({"export", f.db, "walk", (f.dir / "y.gltf").string(), "--unit", "cmu"}).exit_code,
      1);
  EXPECT_FALSE(std::filesystem::exists(f.dir / "y.gltf"));
  EXPECT_EQ(ReadFileOrDie(f.dir / "y.bin"), "keep");
  // Never the database, even with --force, whatever the format says.
  EXPECT_EQ(RunMocapdb({"export", f.db, "walk", f.db, "--format", "npz", "--force"}).exit_code, 1);
  EXPECT_TRUE(std::filesystem::exists(f.db));
  EXPECT_EQ(RunMocapdb({"list", f.db}).exit_code, 0);
}

TEST(ConvertCommand, ATreeKeepsItsRelativePathsAndABadFileDoesNotStopTheRest) {
  TempDir dir;
  std::filesystem::create_directories(dir / "in/sub/deeper");
  const Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 30, 3);
  for (const char* name : {"in/a.bvh", "in/sub/b.bvh", "in/sub/deeper/c.BVH"}) {
    ASSERT_TRUE(WriteBvhFile(motion, (dir / name).string()).ok());
  }
  WriteFileOrDie(dir / "in/sub/broken.bvh", "HIERARCHY\nROOT x\n{\n OFFSET 0 0\n");
  CommandResult result = RunMocapdb({"convert", (dir / "in").string(), "--to", "glb", "--out",
                                     (dir / "out").string(), "--jobs", "2", "--unit", "cmu"});
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_TRUE(Contains(result.err, "broken.bvh")) << result.err;
  EXPECT_TRUE(Contains(result.out, "converted 3 of 4 files")) << result.out;
  std::vector<std::filesystem::path> outputs;
  for (const char* name : {"out/a.glb", "out/sub/b.glb", "out/sub/deeper/c.glb"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
    outputs.push_back(dir / name);
  }
  MOCAPDB_EXPECT_VALID_GLTF(outputs);
}

TEST(ConvertCommand, BesideTheInputByDefaultAndAnUnknownFormatIsAUsageError) {
  TempDir dir;
  const Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 10, 3);
  ASSERT_TRUE(WriteBvhFile(motion, (dir / "m.bvh").string()).ok());
  EXPECT_EQ(RunMocapdb({"convert", (dir / "m.bvh").string(), "--to", "fbx"}).exit_code, 2);
  EXPECT_EQ(RunMocapdb({"convert", (dir / "m.bvh").string(), "--to", "npz"}).exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "m.npz"));
  CommandResult again = RunMocapdb({"convert", (dir / "m.bvh").string(), "--to", "npz"});
  EXPECT_EQ(again.exit_code, 1) << "an existing output needs --force";
}

TEST(ConvertCommand, TwoInputsOfOneOutputAreRefusedBeforeAnythingIsWritten) {
  TempDir dir;
  const Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 10, 3);
  std::filesystem::create_directories(dir / "a");
  std::filesystem::create_directories(dir / "b");
  ASSERT_TRUE(WriteBvhFile(motion, (dir / "a/walk.bvh").string()).ok());
  ASSERT_TRUE(WriteBvhFile(motion, (dir / "b/walk.bvh").string()).ok());
  CommandResult result =
      RunMocapdb({"convert", (dir / "a/walk.bvh").string(), (dir / "b/walk.bvh").string(), "--to",
                  "csv", "--out", (dir / "out").string(), "--force"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_TRUE(Contains(result.err, "would both write")) << result.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out/walk.csv"));
}

TEST(SynthesizeCommand, TheOutChoosesTheWriterAndAnUnknownExtensionWritesNothing) {
  TempDir dir;
  const std::string corpus = (dir / "corpus").string(), db = (dir / "db.mocap").string();
  ASSERT_EQ(RunMocapdb({"generate", corpus, "--motions", "3", "--frames", "200", "--seed", "3"})
                .exit_code,
            0);
  ASSERT_EQ(RunMocapdb({"import", db, corpus, "--no-features"}).exit_code, 0);
  ASSERT_EQ(RunMocapdb({"annotate", db, corpus}).exit_code, 0);
  const std::string fbx = (dir / "out.fbx").string();
  CommandResult refused = RunMocapdb(
      {"synthesize", db, "--start", "synth_0001", "--queries", "Dribble=ForwardD", "--out", fbx});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_TRUE(Contains(refused.err, "bvh, gltf, glb, npz, csv")) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(fbx));
  const std::filesystem::path glb = dir / "out.glb";
  CommandResult result =
      RunMocapdb({"synthesize", db, "--start", "synth_0001", "--queries", "Dribble=ForwardD",
                  "--out", glb.string(), "--unit", "cmu", "--threshold", "20"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(ReadFileOrDie(glb).substr(0, 4), "glTF");
  EXPECT_TRUE(std::filesystem::exists(dir / "out.glb.transitions.json"));
  MOCAPDB_EXPECT_VALID_GLTF((std::vector<std::filesystem::path>{glb}));
}

TEST(GetCommand, PositionsAreTheForwardKinematicsOfTheStoredMotion) {
  Fixture f;
  CommandResult result = RunMocapdb(
      {"get", f.db, "walk", "--frames", "3:5", "--joints", "Head,Hips", "--positions", "--json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json json = nlohmann::json::parse(result.out);
  const uint32_t head = static_cast<uint32_t>(f.motion.skeleton->FindJoint("Head"));
  const uint32_t joints[] = {head, 0};
  std::vector<Vec3> expected(4);
  ASSERT_TRUE(ComputeWorldPoses(f.motion, {{3, 5}, joints}, {expected, {}}).ok());
  ASSERT_EQ(json["frames"].size(), 2u);
  for (size_t f_i = 0; f_i < 2; ++f_i) {
    for (size_t i = 0; i < 2; ++i) {
      const nlohmann::json& p = json["frames"][f_i]["positions"][i];
      const Vec3& e = expected[f_i * 2 + i];
      // The BVH text round trip (export at 7 digits) moves positions by float rounding only.
      EXPECT_NEAR(p[0].get<double>(), e.x, 1e-3);
      EXPECT_NEAR(p[1].get<double>(), e.y, 1e-3);
      EXPECT_NEAR(p[2].get<double>(), e.z, 1e-3);
    }
  }
  CommandResult text = RunMocapdb({"get", f.db, "walk", "--frames", "0:1", "--positions"});
  EXPECT_TRUE(Contains(text.out, "p = (")) << text.out;
}

}  // namespace
}  // namespace mocapdb::testing
