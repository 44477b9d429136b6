// `mocapdb synthesize --path / --path-from` and `mocapdb evaluate` end to end
// on a generated corpus: the path mode writes a BVH and its transitions
// sidecar and prints its path error, evaluate reads both back, and bad paths,
// keys, sidecars and arguments give clear errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::RunMocapdb;
using testing::TempDir;

class PathCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    corpus_ = (dir_ / "corpus").string();
    db_ = (dir_ / "m.mocap").string();
    out_ = (dir_ / "out.bvh").string();
    ASSERT_EQ(RunMocapdb({"generate", corpus_, "--motions", "4", "--frames", "1200"}).exit_code, 0);
    auto imported = RunMocapdb({"import", db_, corpus_});
    ASSERT_EQ(imported.exit_code, 0) << imported.err;
    std::vector<std::string> annotate = {"annotate", db_};
    for (const char* key : {"synth_0001", "synth_0002", "synth_0003", "synth_0004"}) {
      annotate.push_back(corpus_ + "/" + key + ".eaf");
    }
    ASSERT_EQ(RunMocapdb(annotate).exit_code, 0);
  }
  TempDir dir_;
  std::string corpus_, db_, out_;
};

TEST_F(PathCommands, PathModeWritesTheMotionAndSidecarThatEvaluateReads) {
  auto made = RunMocapdb(
      {"synthesize", db_, "--start", "synth_0001", "--path", "0,0 0,60 40,100", "--out", out_});
  ASSERT_EQ(made.exit_code, 0) << made.err;
  EXPECT_NE(made.out.find("path error (root to path, file units): mean"), std::string::npos)
      << made.out;
  ASSERT_TRUE(std::filesystem::exists(out_ + ".transitions.json"));

  auto evaluated = RunMocapdb({"evaluate", out_, "--json"});
  ASSERT_EQ(evaluated.exit_code, 0) << evaluated.err;
  EXPECT_NE(evaluated.out.find("\"feet\":[{\"role\":\"left_foot\",\"joint\":\"LeftFoot\""),
            std::string::npos)
      << evaluated.out;
  EXPECT_NE(evaluated.out.find("\"transitions\":{\"frames\":["), std::string::npos);
  EXPECT_NE(evaluated.out.find("\"sources\":[{\"key\":\"synth_"), std::string::npos);
  // The sidecar's path is measured by default.
  EXPECT_NE(evaluated.out.find("\"path_error\":{\"mean\":"), std::string::npos);

  // An existing output is replaced only with --force, the sidecar too.
  auto again = RunMocapdb({"synthesize", db_, "--start", "synth_0001", "--path-from", "synth_0003",
                           "--query", "Dribble=ForwardD", "--out", out_});
  EXPECT_EQ(again.exit_code, 1);
  auto forced = RunMocapdb({"synthesize", db_, "--start", "synth_0001", "--path-from", "synth_0003",
                            "--query", "Dribble=ForwardD", "--out", out_, "--force", "--json"});
  ASSERT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_NE(forced.out.find("\"path_error\":{\"mean\":"), std::string::npos) << forced.out;
  auto text = RunMocapdb({"evaluate", out_, "--db", db_, "--path-from", "synth_0003"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("foot sliding left_foot (LeftFoot):"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("path error (root to path): mean"), std::string::npos) << text.out;
}

TEST_F(PathCommands, QueriesModeWritesASidecarToo) {
  auto made = RunMocapdb({"synthesize", db_, "--start", "synth_0002", "--queries",
                          "Dribble=ForwardD", "Dribble=StillD", "--out", out_});
  ASSERT_EQ(made.exit_code, 0) << made.err;
  auto evaluated = RunMocapdb({"evaluate", out_, "--json"});
  ASSERT_EQ(evaluated.exit_code, 0) << evaluated.err;
  // The start motion's 1200 frames, then one transition per query.
  EXPECT_NE(evaluated.out.find("\"transitions\":{\"frames\":[{\"frame\":1200,"), std::string::npos)
      << evaluated.out;
  EXPECT_NE(evaluated.out.find("\"sources\":[{\"key\":\"synth_0002\""), std::string::npos);
  EXPECT_NE(evaluated.out.find("\"path_error\":null"), std::string::npos);
}

TEST_F(PathCommands, BadPathsKeysAndSidecarsAreClearErrors) {
  auto bad_point =
      RunMocapdb({"synthesize", db_, "--start", "synth_0001", "--path", "0,0 1,x", "--out", out_});
  EXPECT_EQ(bad_point.exit_code, 1);
  EXPECT_NE(bad_point.err.find("--path: point 2 '1,x': expected two numbers x,z"),
            std::string::npos)
      << bad_point.err;
  auto one_point =
      RunMocapdb({"synthesize", db_, "--start", "synth_0001", "--path", "5,5", "--out", out_});
  EXPECT_EQ(one_point.exit_code, 1);
  EXPECT_NE(one_point.err.find("at least two distinct points"), std::string::npos);
  auto unknown = RunMocapdb(
      {"synthesize", db_, "--start", "synth_0001", "--path-from", "nope", "--out", out_});
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.err.find("nope"), std::string::npos) << unknown.err;
  auto late = RunMocapdb(
      {"synthesize", db_, "--start", "synth_0001@1190", "--path", "0,0 0,50", "--out", out_});
  EXPECT_EQ(late.exit_code, 1);
  EXPECT_NE(late.err.find("synth_0001"), std::string::npos) << late.err;
  EXPECT_EQ(RunMocapdb({"synthesize", db_, "--start", "synth_0001", "--path", "0,0 0,50",
                        "--queries", "Dribble=StillD", "--out", out_})
                .exit_code,
            2);
  EXPECT_FALSE(std::filesystem::exists(out_));

  ASSERT_EQ(
      RunMocapdb({"synthesize", db_, "--start", "synth_0001", "--path", "0,0 0,50", "--out", out_})
          .exit_code,
      0);
  std::ofstream(out_ + ".transitions.json") << "{\"version\":1,\"mode\":\"path\",";
  auto broken = RunMocapdb({"evaluate", out_});
  EXPECT_EQ(broken.exit_code, 1);
  EXPECT_NE(broken.err.find(".transitions.json: parse error at line 1, column 28"),
            std::string::npos)
      << broken.err;
  EXPECT_EQ(RunMocapdb({"evaluate", out_, "--transitions", "3,x"}).exit_code, 2);
  auto given = RunMocapdb({"evaluate", out_, "--transitions", "3,40"});
  EXPECT_EQ(given.exit_code, 0) << given.err;
  EXPECT_NE(given.out.find("transition at 40: pose jump"), std::string::npos) << given.out;
  // A pose jump is a sum over joints: the line says so and gives the ordinary frames' median.
  EXPECT_TRUE(std::regex_search(
      given.out, std::regex("transition at 40: pose jump [0-9.e+-]+ rad \\(summed "
                            "over [0-9]+ joints; ordinary frames: median [0-9.e+-]+\\)")))
      << given.out;
}

}  // namespace
}  // namespace mocapdb
