// `mocapdb features` and `mocapdb match` end to end on a generated corpus:
// import computes the features, `features` keeps valid ones and reports schema
// errors with file and line, `match` finds frames inside a phase query's hits,
// `rm` takes a motion's features with it, and a motion replaced without
// features is left out of `match` and named in its --json.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::RunMocapdb;
using testing::TempDir;

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

class MatchCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    corpus_ = (dir_ / "corpus").string();
    db_ = (dir_ / "m.mocap").string();
    ASSERT_EQ(RunMocapdb({"generate", corpus_, "--motions", "4", "--frames", "700"}).exit_code, 0);
    auto imported = RunMocapdb({"import", db_, corpus_});
    ASSERT_EQ(imported.exit_code, 0) << imported.err;
    std::vector<std::string> annotate = {"annotate", db_};
    for (const char* key : {"synth_0001", "synth_0002", "synth_0003", "synth_0004"}) {
      annotate.push_back(corpus_ + "/" + key + ".eaf");
    }
    auto annotated = RunMocapdb(annotate);
    ASSERT_EQ(annotated.exit_code, 0) << annotated.err;
  }
  TempDir dir_;
  std::string corpus_, db_;
};

TEST_F(MatchCommands, ImportComputesTheFeaturesAndFeaturesKeepsThem) {
  auto again = RunMocapdb({"features", db_});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("features of 0 motions computed, 4 kept, 0 failed (27 values"),
            std::string::npos)
      << again.out;
  auto show =
      RunMocapdb({"features", db_, "--show", "synth_0002", "--frames", "578:582", "--json"});
  ASSERT_EQ(show.exit_code, 0) << show.err;
  EXPECT_NE(show.out.find("\"names\":[\"left_foot_position.x\""), std::string::npos) << show.out;
  // 700 frames at 120 fps: frames from 580 on lack the sample 1 s ahead.
  EXPECT_EQ(Count(show.out, "\"complete\":true"), 2u) << show.out;
  EXPECT_EQ(Count(show.out, "\"complete\":false,\"raw\":null,\"normalised\":null"), 2u);
}

TEST_F(MatchCommands, AnExclusionPastTheLastFrameLeavesOutTheWholeMotion) {
  // FRAME + N + 1 wrapped in 32 bits: 2^32 - 1 left out frames [0, 200) only, and the frame
  // searched from came back as its own best match at cost 0.
  auto wide = RunMocapdb({"match", db_, "--after", "synth_0001@200", "--exclude-near", "4294967295",
                          "--k", "20", "--json"});
  ASSERT_EQ(wide.exit_code, 0) << wide.err;
  EXPECT_EQ(wide.out.find("\"synth_0001\""), std::string::npos) << wide.out;
}

TEST_F(MatchCommands, MatchFindsFramesInsideTheQuerysHits) {
  auto all = RunMocapdb({"match", db_, "--after", "synth_0001@200", "--k", "4", "--json"});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  EXPECT_EQ(Count(all.out, "\"key\":"), 4u) << all.out;
  EXPECT_EQ(Count(all.out, "\"segment\":null"), 4u) << all.out;
  EXPECT_NE(all.out.find("\"budget_exhausted\":false"), std::string::npos);

  auto filtered = RunMocapdb({"match", db_, "--after", "synth_0001@200", "--query",
                              "Dribble=ForwardD", "--k", "3", "--rerank", "dtw", "--json"});
  ASSERT_EQ(filtered.exit_code, 0) << filtered.err;
  EXPECT_EQ(Count(filtered.out, "\"segment\":{\"index\":"), 3u) << filtered.out;
  EXPECT_EQ(Count(filtered.out, "\"dtw\":"), 3u) << filtered.out;

  auto text = RunMocapdb({"match", db_, "--after", "synth_0003@10"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("candidate frames evaluated"), std::string::npos) << text.out;

  auto incomplete = RunMocapdb({"match", db_, "--after", "synth_0001@690"});
  EXPECT_EQ(incomplete.exit_code, 1);
  EXPECT_NE(incomplete.err.find("frame 690 of 'synth_0001' is incomplete"), std::string::npos)
      << incomplete.err;
  EXPECT_EQ(RunMocapdb({"match", db_, "--after", "synth_0001"}).exit_code, 2);
}

TEST_F(MatchCommands, SchemaErrorsNameTheFileAndRmTakesTheFeatures) {
  testing::WriteFileOrDie(dir_ / "bad.schema", "feature a speed hips 0 1\n");
  auto bad = RunMocapdb({"features", db_, "--schema", (dir_ / "bad.schema").string()});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("bad.schema:1:11: unknown quantity 'speed'"), std::string::npos)
      << bad.err;

  testing::WriteFileOrDie(dir_ / "toes.schema",
                          "joint left_foot NoSuchToe\nfeature lf position left_foot 0 1\n");
  auto unbound = RunMocapdb({"features", db_, "--schema", (dir_ / "toes.schema").string()});
  EXPECT_EQ(unbound.exit_code, 1);
  EXPECT_NE(unbound.err.find("synth_0001: the schema binds role 'left_foot' to joint 'NoSuchToe'"),
            std::string::npos)
      << unbound.err;
  auto match = RunMocapdb({"match", db_, "--after", "synth_0001@200"});
  EXPECT_EQ(match.exit_code, 1);
  // The reason is the binding's, not only "no features" (spec/features.md 4.3).
  EXPECT_NE(match.err.find("left out: synth_0001: the schema binds role 'left_foot' to joint "
                           "'NoSuchToe'"),
            std::string::npos)
      << match.err;

  testing::WriteFileOrDie(dir_ / "toes.schema",
                          "joint left_foot LeftToeBase\nfeature lf position left_foot 0 1\n");
  auto toes = RunMocapdb({"features", db_, "--schema", (dir_ / "toes.schema").string()});
  ASSERT_EQ(toes.exit_code, 0) << toes.err;
  EXPECT_NE(toes.out.find("features of 4 motions computed, 0 kept, 0 failed (3 values"),
            std::string::npos)
      << toes.out;
  ASSERT_EQ(RunMocapdb({"rm", db_, "synth_0002"}).exit_code, 0);
  auto after = RunMocapdb({"features", db_});
  EXPECT_NE(after.out.find("0 motions computed, 3 kept"), std::string::npos) << after.out;
  auto match_after = RunMocapdb({"match", db_, "--after", "synth_0001@200", "--k", "50"});
  ASSERT_EQ(match_after.exit_code, 0) << match_after.err;
  EXPECT_EQ(match_after.out.find("synth_0002"), std::string::npos);
}

TEST_F(MatchCommands, AMotionReplacedWithoutFeaturesIsLeftOutAndNamed) {
  const std::string extra = (dir_ / "extra").string();
  ASSERT_EQ(
      RunMocapdb({"generate", extra, "--motions", "1", "--frames", "300", "--seed", "9"}).exit_code,
      0);
  auto bare = RunMocapdb({"import", db_, extra + "/synth_0001.bvh", "--replace", "--no-features"});
  ASSERT_EQ(bare.exit_code, 0) << bare.err;
  auto match = RunMocapdb({"match", db_, "--after", "synth_0002@200", "--k", "500", "--json"});
  ASSERT_EQ(match.exit_code, 0) << match.err;
  EXPECT_EQ(match.out.find("\"key\":\"synth_0001\",\"frame\""), std::string::npos) << match.out;
  EXPECT_NE(match.out.find("\"left_out\":[{\"key\":\"synth_0001\",\"reason\":\""),
            std::string::npos)
      << match.out;
  // --no-features left the replaced motion's old section: stale, never used.
  EXPECT_NE(match.out.find("the features of motion 'synth_0001' are stale (offset 16: 700 frames, "
                           "the motion has 300; run mocapdb features"),
            std::string::npos)
      << match.out;
  auto text = RunMocapdb({"match", db_, "--after", "synth_0002@200"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.err.find("mocapdb match: left out synth_0001: "), std::string::npos) << text.err;
}

}  // namespace
}  // namespace mocapdb
