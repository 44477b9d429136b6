// `mocapdb generate`: the generated corpus on disk.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "mocapdb/bvh_reader.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::ReadFileOrDie;
using testing::RunMocapdb;
using testing::TempDir;

TEST(GenerateCommand, WritesABvhAndAnEafPerMotionPlusTheLongOne) {
  TempDir dir;
  auto result = RunMocapdb({"generate", (dir / "corpus").string(), "--motions", "3", "--frames",
                            "120", "--seed", "9", "--long-frames", "1500"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  for (std::string stem : {"synth_0001", "synth_0002", "synth_0003", "synth_long"}) {
    auto bvh = dir / "corpus" / (stem + ".bvh");
    ASSERT_TRUE(std::filesystem::exists(bvh)) << bvh;
    EXPECT_TRUE(std::filesystem::exists(dir / "corpus" / (stem + ".eaf"))) << stem;
    auto document = ReadBvhFile(bvh.string());
    ASSERT_TRUE(document.ok()) << document.status().ToString();
    EXPECT_EQ(document->motion.joint_count(), 31u);
    EXPECT_EQ(document->motion.frame_count, stem == "synth_long" ? 1500u : 120u);
    EXPECT_TRUE(document->warnings.empty());
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "corpus" / "synth_0004.bvh"));
}

TEST(GenerateCommand, SameSeedWritesTheSameBytesAndAnotherSeedDoesNot) {
  TempDir dir;
  for (auto [name, seed] : {std::pair{"a", "5"}, {"b", "5"}, {"c", "6"}}) {
    auto result = RunMocapdb(
        {"generate", (dir / name).string(), "--motions", "2", "--frames", "60", "--seed", seed});
    ASSERT_EQ(result.exit_code, 0) << result.err;
  }
  for (std::string file : {"synth_0001.bvh", "synth_0002.bvh", "synth_0002.eaf"}) {
    EXPECT_EQ(ReadFileOrDie(dir / "a" / file), ReadFileOrDie(dir / "b" / file)) << file;
    EXPECT_NE(ReadFileOrDie(dir / "a" / file), ReadFileOrDie(dir / "c" / file)) << file;
  }
  EXPECT_NE(ReadFileOrDie(dir / "a" / "synth_0001.bvh"),
            ReadFileOrDie(dir / "a" / "synth_0002.bvh"));
}

TEST(GenerateCommand, RejectsBadArgumentsWithUsage) {
  TempDir dir;
  EXPECT_EQ(RunMocapdb({"generate"}).exit_code, 2);
  auto bad = RunMocapdb({"generate", dir.path().string(), "--motions", "many"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--motions"), std::string::npos) << bad.err;
  EXPECT_EQ(RunMocapdb({"generate", dir.path().string(), "--frames", "99999999999"}).exit_code, 2);
  EXPECT_EQ(RunMocapdb({"generate", dir.path().string(), "--bogus", "1"}).exit_code, 2);
}

TEST(GenerateCommand, FailsCleanlyWhenTheDirectoryCannotBeMade) {
  TempDir dir;
  testing::WriteFileOrDie(dir / "file", "x");
  auto result = RunMocapdb({"generate", (dir / "file" / "sub").string(), "--motions", "1"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("mocapdb generate:"), std::string::npos) << result.err;
}

// `synth` was the command's name: it still runs it, with a warning.
TEST(GenerateCommand, TheOldNameRunsItWithAWarning) {
  TempDir dir;
  auto result = RunMocapdb({"synth", (dir / "old").string(), "--motions", "1", "--frames", "30"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.err.find("mocapdb: warning: 'synth' is now 'generate'"), std::string::npos)
      << result.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "old" / "synth_0001.bvh"));
}

TEST(GenerateCommand, HelpDescribesTheOptions) {
  auto result = RunMocapdb({"generate", "--help"});
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_NE(result.out.find("--long-frames"), std::string::npos);
  EXPECT_NE(result.out.find("Dribble"), std::string::npos);
}

}  // namespace
}  // namespace mocapdb
