// Role binding end to end (spec/features.md sections 2.1, 2.4 and 4.3): a
// database of generated rigs in every naming style (and a four-legged one) has
// every motion searched, `features --explain` says which rule bound each
// joint, and every motion left out says why in features, info, list and match.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::RunMocapdb;
using testing::TempDir;

const std::vector<std::string> kRigKeys = {
    "rig_blender",      "rig_character_creator", "rig_cmu",
    "rig_lower_prefix", "rig_mixamo_numbered",   "rig_quadruped",
    "rig_side_last",    "rig_snake_case",        "rig_spaced_namespace",
    "rig_suffix",       "rig_unnamed",           "rig_upper_case"};

// A three-frame rig of one joint above the root: no legs, no leg names.
constexpr char kPole[] =
    "HIERARCHY\nROOT Base\n{\n  OFFSET 0 0 0\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
    "  JOINT Mid\n  {\n    OFFSET 0 1 0\n    CHANNELS 3 Zrotation Yrotation Xrotation\n"
    "    End Site\n    {\n      OFFSET 0 1 0\n    }\n  }\n}\n"
    "MOTION\nFrames: 3\nFrame Time: 0.0333333\n"
    "0 0 0 0 0 0 0 0 0\n0 0 0 0 0 0 0 0 0\n0 0 0 0 0 0 0 0 0\n";

class RigBindingCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    corpus_ = (dir_ / "rigs").string();
    db_ = (dir_ / "rigs.mocap").string();
    auto generated =
        RunMocapdb({"generate", corpus_, "--motions", "0", "--frames", "300", "--rigs"});
    ASSERT_EQ(generated.exit_code, 0) << generated.err;
    auto imported = RunMocapdb({"import", db_, corpus_});
    ASSERT_EQ(imported.exit_code, 0) << imported.err;
  }
  TempDir dir_;
  std::string corpus_, db_;
};

TEST_F(RigBindingCommands, AMixedRigDatabaseSearchesEveryMotion) {
  auto features = RunMocapdb({"features", db_});
  ASSERT_EQ(features.exit_code, 0) << features.out << features.err;
  EXPECT_NE(features.out.find("features of 0 motions computed, 12 kept, 0 failed"),
            std::string::npos)
      << features.out;
  EXPECT_EQ(features.out.find("left out"), std::string::npos) << features.out;
  for (const std::string& key : kRigKeys) {
    auto match = RunMocapdb(
        {"match", db_, "--after", key + "@50", "--k", "1", "--exclude-near", "0", "--json"});
    ASSERT_EQ(match.exit_code, 0) << key << ": " << match.err;
    // Frame 50 itself is left out; its nearest pose is a neighbour in the same motion.
    EXPECT_EQ(match.out.find("{\"matches\":[{\"key\":\"" + key + "\",\"frame\":"), 0u) << match.out;
    EXPECT_NE(match.out.find("\"left_out\":[]"), std::string::npos) << match.out;
  }
}

TEST_F(RigBindingCommands, ExplainSaysWhichRuleBoundEachJoint) {
  auto unnamed = RunMocapdb({"features", db_, "--explain", "rig_unnamed"});
  ASSERT_EQ(unnamed.exit_code, 0) << unnamed.err;
  EXPECT_NE(unnamed.out.find("  left_foot    joint_4                          4  structure "),
            std::string::npos)
      << unnamed.out;
  auto named = RunMocapdb({"features", db_, "--explain", "rig_mixamo_numbered", "--json"});
  ASSERT_EQ(named.exit_code, 0) << named.err;
  EXPECT_NE(named.out.find("{\"role\":\"left_foot\",\"joint\":\"mixamorig7:LeftFoot\",\"index\":4,"
                           "\"rule\":\"name\",\"detail\":\"word 'foot' (left)\"}"),
            std::string::npos)
      << named.out;

  testing::WriteFileOrDie(dir_ / "pole.bvh", kPole);
  ASSERT_EQ(RunMocapdb({"import", db_, (dir_ / "pole.bvh").string()}).exit_code, 0);
  auto pole = RunMocapdb({"features", db_, "--explain", "pole", "--json"});
  EXPECT_EQ(pole.exit_code, 1);
  EXPECT_NE(pole.out.find("\"bound\":false"), std::string::npos) << pole.out;
  EXPECT_NE(pole.out.find("{\"role\":\"left_foot\",\"joint\":null,\"index\":null,\"rule\":null,"
                          "\"detail\":\"tried names foot, ankle (left); structure: no chain "
                          "from the hips ends below them with a downward bone\"}"),
            std::string::npos)
      << pole.out;
}

TEST_F(RigBindingCommands, EveryMotionLeftOutSaysWhy) {
  testing::WriteFileOrDie(dir_ / "pole.bvh", kPole);
  const std::string short_dir = (dir_ / "short").string();
  ASSERT_EQ(RunMocapdb({"generate", short_dir, "--motions", "1", "--frames", "30"}).exit_code, 0);
  ASSERT_EQ(RunMocapdb({"import", db_, (dir_ / "pole.bvh").string(), short_dir}).exit_code, 0);
  const std::string unbound =
      "pole: no joint for role 'left_foot' (tried names foot, ankle (left); structure: no chain "
      "from the hips ends below them with a downward bone); bind one with a line 'joint "
      "left_foot NAME' in a schema file";
  const std::string too_short =
      "too short for the schema's offsets: 30 frames, a complete frame needs at least 121 "
      "(offsets 0 to 120 frames at frame time 0.00833333 s)";

  auto features = RunMocapdb({"features", db_});
  EXPECT_EQ(features.exit_code, 1);
  EXPECT_NE(features.out.find("left out: pole: " + unbound + "\n"), std::string::npos)
      << features.out;
  EXPECT_NE(features.out.find("left out: synth_0001: " + too_short + "\n"), std::string::npos)
      << features.out;

  auto info = RunMocapdb({"info", db_, "synth_0001", "--json"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("\"left_out\":\"" + too_short + "\"}"), std::string::npos) << info.out;
  auto searchable = RunMocapdb({"info", db_, "rig_cmu", "--json"});
  EXPECT_NE(searchable.out.find("\"left_out\":null}"), std::string::npos) << searchable.out;

  const std::string listed = "\"left_out\":[{\"key\":\"pole\",\"reason\":\"" + unbound +
                             "\"},{\"key\":\"synth_0001\",\"reason\":\"" + too_short + "\"}]";
  auto list = RunMocapdb({"list", db_, "--json"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_NE(list.out.find(listed), std::string::npos) << list.out;
  auto match = RunMocapdb({"match", db_, "--after", "rig_cmu@50", "--json"});
  ASSERT_EQ(match.exit_code, 0) << match.err;
  EXPECT_NE(match.out.find(listed), std::string::npos) << match.out;
}

}  // namespace
}  // namespace mocapdb
