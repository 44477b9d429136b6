// The --json of `list`, `info` and `check` (spec/cli.md): strictly valid JSON
// whose values agree with the text output and with the database.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/bvh_writer.h"
#include "tests/cli/strict_json.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::CommandResult;
using testing::Json;
using testing::ParseJson;
using testing::ReadFileOrDie;
using testing::RunMocapdb;
using testing::TempDir;
using testing::WriteFileOrDie;

// A database of two motions (60 frames full, 80 frames frame:10) in `dir`.
std::string TwoMotions(const TempDir& dir) {
  const std::string db = (dir / "db.mocap").string();
  for (int i = 0; i < 2; ++i) {
    const Motion motion = synth::GenerateMotion(synth::CmuLikeSkeleton(), 60 + 20 * i, 3 + i);
    std::string name = "m";  // not "m" + ...: a GCC 12 -Wrestrict false alarm
    name += std::to_string(i);
    const std::string path = (dir / (name + ".bvh")).string();
    EXPECT_TRUE(WriteBvhFile(motion, path).ok());
    const CommandResult import =
        RunMocapdb({"import", db, path, "--layout", i == 0 ? "full" : "frame:10"});
    EXPECT_EQ(import.exit_code, 0) << import.err;
  }
  return db;
}

TEST(JsonOutput, ListHasEveryMotionSortedWithItsShape) {
  TempDir dir;
  const std::string db = TwoMotions(dir);
  const CommandResult list = RunMocapdb({"list", db, "--json"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  const Json json = ParseJson(list.out);
  ASSERT_EQ(json.at("motions").size(), 2u);
  EXPECT_EQ(json.at("motions").at(0).at("key").get<std::string>(), "m0");
  EXPECT_EQ(json.at("motions").at(0).at("frame_count").get<double>(), 60);
  EXPECT_EQ(json.at("motions").at(0).at("joint_count").get<double>(), 31);
  EXPECT_EQ(json.at("motions").at(0).at("layout").get<std::string>(), "full");
  EXPECT_EQ(json.at("motions").at(1).at("key").get<std::string>(), "m1");
  EXPECT_EQ(json.at("motions").at(1).at("frame_count").get<double>(), 80);
  EXPECT_EQ(json.at("motions").at(1).at("layout").get<std::string>(), "frame:10");
  EXPECT_NEAR(json.at("motions").at(1).at("frame_time").get<double>(), 1.0 / 120, 1e-9);
  EXPECT_EQ(json.at("damaged").get<double>(), 0);
  // The text form lists the same motions.
  const CommandResult text = RunMocapdb({"list", db});
  EXPECT_EQ(text.out, "m0\t60\t31\tfull\nm1\t80\t31\tframe:10\n");
}

// One motion's header (spec/cli.md) is the same in `list`, `info DB KEY` and
// `get`: each only adds its own fields after it (the layout and the lossy
// record in list and info).
TEST(JsonOutput, ListInfoAndGetShareTheMotionHeader) {
  TempDir dir;
  const std::string db = TwoMotions(dir);
  const Json list = ParseJson(RunMocapdb({"list", db, "--json"}).out);
  const Json info = ParseJson(RunMocapdb({"info", db, "m1", "--json"}).out);
  const Json get = ParseJson(RunMocapdb({"get", db, "m1", "--frames", "2:4", "--json"}).out);
  const Json& listed = list.at("motions").at(1);
  ASSERT_EQ(listed.size(), 6u) << listed;  // the header, layout and lossy
  for (const Json* shown : {&info, &get}) {
    for (const char* name : {"key", "frame_count", "joint_count", "frame_time"}) {
      EXPECT_EQ(shown->at(name), listed.at(name)) << name << " in " << *shown;
    }
  }
  EXPECT_EQ(info.at("layout"), listed.at("layout"));
  EXPECT_EQ(info.at("lossy"), listed.at("lossy"));
  EXPECT_TRUE(listed.at("lossy").is_null()) << "stored exactly";
  EXPECT_FALSE(get.contains("layout")) << "a relayout changes no data get prints";
  EXPECT_EQ(info.at("frame_count"), 80);
  EXPECT_EQ(info.at("translated_joints"), 1);
  EXPECT_EQ(info.at("fragments"), 8);
  EXPECT_EQ(get.at("joints").size(), 31u);
  EXPECT_EQ(get.at("frames").size(), 2u);
}

TEST(JsonOutput, InfoOfTheDatabaseCountsMotionsFramesAndLayouts) {
  TempDir dir;
  const std::string db = TwoMotions(dir);
  const CommandResult info = RunMocapdb({"info", db, "--json"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const Json json = ParseJson(info.out);
  EXPECT_EQ(json.at("database").get<std::string>(), db);
  EXPECT_EQ(json.at("motions").get<double>(), 2);
  EXPECT_EQ(json.at("frames").get<double>(), 140);
  EXPECT_EQ(json.at("damaged").get<double>(), 0);
  // As the text form says it.
  const CommandResult text = RunMocapdb({"info", db});
  EXPECT_NE(
      text.out.find("generation: " +
                    std::to_string(static_cast<int>(json.at("generation").get<double>())) + "\n"),
      std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("motions: 2 (140 frames)"), std::string::npos) << text.out;
  EXPECT_EQ(json.at("layouts").at("full").get<double>(), 1);
  EXPECT_EQ(json.at("layouts").at("frame:10").get<double>(), 1);
  EXPECT_GE(json.at("file_bytes").get<double>(), json.at("live_bytes").get<double>());
  EXPECT_GT(json.at("live_bytes").get<double>(), 0);
}

TEST(JsonOutput, CheckSaysOkOrListsEachProblemWithItsOffset) {
  TempDir dir;
  const std::string db = TwoMotions(dir);
  const CommandResult sound = RunMocapdb({"check", db, "--json"});
  ASSERT_EQ(sound.exit_code, 0) << sound.err;
  const Json ok = ParseJson(sound.out);
  EXPECT_TRUE(ok.at("ok").get<bool>());
  EXPECT_EQ(ok.at("problems").size(), 0u);
  EXPECT_EQ(ok.at("motions").get<double>(), 2);

  std::string bytes = ReadFileOrDie(db);
  bytes[10000] = static_cast<char>(bytes[10000] ^ 0x55);
  WriteFileOrDie(db, bytes);
  const CommandResult damaged = RunMocapdb({"check", db, "--json"});
  EXPECT_EQ(damaged.exit_code, 1);
  const Json bad = ParseJson(damaged.out);
  EXPECT_FALSE(bad.at("ok").get<bool>());
  ASSERT_GE(bad.at("problems").size(), 1u);
  EXPECT_NE(bad.at("problems").at(0).get<std::string>().find("offset"), std::string::npos)
      << bad.at("problems").at(0).get<std::string>();
  EXPECT_NE(damaged.err.find("problems in"), std::string::npos) << damaged.err;
}

}  // namespace
}  // namespace mocapdb
