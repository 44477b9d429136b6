// The --json of `list`, `info` and `check` (spec/cli.md): strictly valid JSON
// whose values agree with the text output and with the database.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "generated_corpus/synthetic_corpus.h"
#include "mocapdb/bvh_writer.h"
#include "tests/cli/json_value.h"
#include "tests/cli/strict_json.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::CommandResult;
using testing::Json;
using testing::ParseJson;
using testing::ReadFileOrDie;
using testing::RunMocapdb;
using testing::StrictJson;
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

Json ValidJson(const CommandResult& result) {
  std::string error;
  EXPECT_TRUE(StrictJson::Valid(result.out, &error)) << error << "\n" << result.out;
  return ParseJson(result.out);
}

TEST(JsonOutput, ListHasEveryMotionSortedWithItsShape) {
  TempDir dir;
  const std::string db = TwoMotions(dir);
  const CommandResult list = RunMocapdb({"list", db, "--json"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  const Json json = ValidJson(list);
  ASSERT_EQ(json["motions"].size(), 2u);
  EXPECT_EQ(json["motions"][0]["key"].str(), "m0");
  EXPECT_EQ(json["motions"][0]["frame_count"].number(), 60);
  EXPECT_EQ(json["motions"][0]["joint_count"].number(), 31);
  EXPECT_EQ(json["motions"][0]["layout"].str(), "full");
  EXPECT_EQ(json["motions"][1]["key"].str(), "m1");
  EXPECT_EQ(json["motions"][1]["frame_count"].number(), 80);
  EXPECT_EQ(json["motions"][1]["layout"].str(), "frame:10");
  EXPECT_NEAR(json["motions"][1]["frame_time"].number(), 1.0 / 120, 1e-9);
  EXPECT_EQ(json["damaged"].number(), 0);
  // The text form lists the same motions.
  const CommandResult text = RunMocapdb({"list", db});
  EXPECT_EQ(text.out, "m0\t60\t31\tfull\nm1\t80\t31\tframe:10\n");
}

TEST(JsonOutput, InfoOfTheDatabaseCountsMotionsFramesAndLayouts) {
  TempDir dir;
  const std::string db = TwoMotions(dir);
  const CommandResult info = RunMocapdb({"info", db, "--json"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const Json json = ValidJson(info);
  EXPECT_EQ(json["database"].str(), db);
  EXPECT_EQ(json["motions"].number(), 2);
  EXPECT_EQ(json["frames"].number(), 140);
  EXPECT_EQ(json["damaged"].number(), 0);
  // As the text form says it.
  const CommandResult text = RunMocapdb({"info", db});
  EXPECT_NE(text.out.find("generation: " +
                          std::to_string(static_cast<int>(json["generation"].number())) + "\n"),
            std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("motions: 2 (140 frames)"), std::string::npos) << text.out;
  EXPECT_EQ(json["layouts"]["full"].number(), 1);
  EXPECT_EQ(json["layouts"]["frame:10"].number(), 1);
  EXPECT_GE(json["file_bytes"].number(), json["live_bytes"].number());
  EXPECT_GT(json["live_bytes"].number(), 0);
}

TEST(JsonOutput, CheckSaysOkOrListsEachProblemWithItsOffset) {
  TempDir dir;
  const std::string db = TwoMotions(dir);
  const CommandResult sound = RunMocapdb({"check", db, "--json"});
  ASSERT_EQ(sound.exit_code, 0) << sound.err;
  const Json ok = ValidJson(sound);
  EXPECT_TRUE(ok["ok"].boolean());
  EXPECT_EQ(ok["problems"].size(), 0u);
  EXPECT_EQ(ok["motions"].number(), 2);

  std::string bytes = ReadFileOrDie(db);
  bytes[10000] = static_cast<char>(bytes[10000] ^ 0x55);
  WriteFileOrDie(db, bytes);
  const CommandResult damaged = RunMocapdb({"check", db, "--json"});
  EXPECT_EQ(damaged.exit_code, 1);
  const Json bad = ValidJson(damaged);
  EXPECT_FALSE(bad["ok"].boolean());
  ASSERT_GE(bad["problems"].size(), 1u);
  EXPECT_NE(bad["problems"][0].str().find("offset"), std::string::npos) << bad["problems"][0].str();
  EXPECT_NE(damaged.err.find("problems in"), std::string::npos) << damaged.err;
}

}  // namespace
}  // namespace mocapdb
