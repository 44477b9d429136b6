// `mocapdb evaluate` against hostile transitions and sidecars (issue 29): a
// transition frame near 2^32, sidecars with numbers JSON does not allow, wrong
// types, values out of range, a huge unknown member and more path points than
// the limit. Each is a clear error naming the file and the place, or a result.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::RunMocapdb;
using testing::TempDir;
using testing::WriteFileOrDie;

class EvaluateSidecar : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(
        RunMocapdb({"generate", (dir_ / "corpus").string(), "--motions", "1", "--frames", "300"})
            .exit_code,
        0);
    bvh_ = (dir_ / "corpus" / "synth_0001.bvh").string();
    sidecar_ = (dir_ / "out.transitions.json").string();
  }

  // A sound sidecar of the 300-frame motion in two segments, with `extra`
  // members appended to the top object and `path` its path member.
  static std::string Sidecar(const std::string& extra = "",
                             const std::string& path = "[[0,0],[100,0]]",
                             const std::string& frame_time = "0.008333",
                             const std::string& key = "synth_0001") {
    return "{\"version\":1,\"mode\":\"path\",\"frame_time\":" + frame_time +
           ",\"frame_count\":300,\"segments\":[{\"output\":[0,100],\"key\":\"synth_0001\","
           "\"source\":[0,100],\"cost\":null,\"query\":null},{\"output\":[100,300],\"key\":\"" +
           key + "\",\"source\":[10,210],\"cost\":1.5,\"query\":null}],\"transitions\":[100]," +
           "\"path\":" + path + extra + "}";
  }

  // evaluate with `text` as the sidecar.
  testing::CommandResult Evaluate(const std::string& text) {
    WriteFileOrDie(sidecar_, text);
    return RunMocapdb({"evaluate", bvh_, "--sidecar", sidecar_, "--json"}, {.seconds = 120});
  }

  void ExpectRefused(const std::string& text, const std::string& message) {
    auto result = Evaluate(text);
    EXPECT_EQ(result.exit_code, 1) << result.out;
    EXPECT_NE(result.err.find("out.transitions.json: " + message), std::string::npos) << result.err;
  }

  TempDir dir_;
  std::string bvh_, sidecar_;
};

TEST_F(EvaluateSidecar, TransitionFramesNearTwoToThe32AreNotMeasurable) {
  auto result = RunMocapdb({"evaluate", bvh_, "--transitions", "4294967294,4294967295,150,299"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("transition at 4294967294: not measurable (past the last frame)"),
            std::string::npos)
      << result.out;
  EXPECT_NE(result.out.find("transition at 4294967295: not measurable (past the last frame)"),
            std::string::npos);
  EXPECT_NE(result.out.find("transition at 299: not measurable (too near an end)"),
            std::string::npos);
  EXPECT_NE(result.out.find("transition at 150: pose jump"), std::string::npos);
}

TEST_F(EvaluateSidecar, ASoundSidecarIsReadWithSurrogatePairsAndUnknownMembers) {
  // U+1F600 as Python's json.dump writes it, and an unknown member of a million values.
  std::string unknown = ",\"notes\":{\"samples\":[";
  for (int i = 0; i < 1'000'000; ++i) unknown += i == 0 ? "[1,{\"a\":[2]}]" : ",[1,{\"a\":[2]}]";
  unknown += "]}";
  auto result = Evaluate(Sidecar(unknown, "[[0,0],[100,0]]", "0.008333", "k\\ud83d\\ude00"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("\"key\":\"k\xf0\x9f\x98\x80\""), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("\"path_error\":{\"mean\":"), std::string::npos) << result.out;
}

TEST_F(EvaluateSidecar, NumbersJsonDoesNotAllowAreSyntaxErrorsWithLineAndColumn) {
  ExpectRefused(Sidecar("", "[[0725,0],[100,0]]"), "parse error at line 1, column");
  ExpectRefused(Sidecar("", "[[725.,0],[100,0]]"), "parse error at line 1, column");
  ExpectRefused(Sidecar("", "[[0,0],[100,0]]", "0.008333", "\\ud83d"), "parse error at line 1");
  ExpectRefused("{\"version\":1,", "parse error at line 1, column 14");
}

TEST_F(EvaluateSidecar, WrongTypesAndValuesOutOfRangeNameTheMember) {
  ExpectRefused(Sidecar("", "5"), "path: expected an array");
  ExpectRefused(Sidecar("", "{\"x\":1}"), "path: expected an array");
  ExpectRefused(Sidecar("", "[[1e308,0],[100,0]]"), "path point 1: expected [x, z], numbers");
  ExpectRefused(Sidecar("", "[[0,0],[100,0,3]]"), "path point 2: expected [x, z]");
  ExpectRefused(Sidecar("", "[[0,0],[100,0]]", "0"), "frame_time: expected a positive number");
  ExpectRefused(Sidecar("", "[[0,0],[100,0]]", "-1"), "frame_time: expected a positive number");
  ExpectRefused(Sidecar(",\"frame_count\":300"), "frame_count: given twice");
  ExpectRefused(Sidecar(",\"transitions\":[100]"), "transitions: given twice");
  std::string bad_range = Sidecar();
  bad_range.replace(bad_range.find("[10,210]"), 8, "[210,10]");
  ExpectRefused(bad_range, "segment 2: source: ends before it begins");
  std::string fractional = Sidecar();
  fractional.replace(fractional.find("[0,100]"), 7, "[0,1e2]");
  ExpectRefused(fractional, "segment 1: output: expected a frame number");
  std::string wrong_transitions = Sidecar();
  wrong_transitions.replace(wrong_transitions.find("[100]"), 5, "[101]");
  ExpectRefused(wrong_transitions, "transitions: are not the starts of the segments");
}

TEST_F(EvaluateSidecar, MorePathPointsThanTheLimitAreRefused) {
  std::string points = "[[0,0]";
  for (int i = 1; i <= (1 << 22); ++i) points += ",[" + std::to_string(i % 1000) + ",1]";
  points += "]";
  ExpectRefused(Sidecar("", points), "path: more than 4194304 points");
}

}  // namespace
}  // namespace mocapdb
