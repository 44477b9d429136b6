// One spelling per option across the subcommands (spec/cli.md, "Renamed"):
// a time budget is `--budget` with its unit in match, select and query, the K
// best are `--k K` in match and select, and a frame range is A:B. The old
// spellings still run, with a warning naming the new one.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "tests/cli/strict_json.h"
#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::CommandResult;
using testing::Json;
using testing::ParseJson;
using testing::RunMocapdb;
using testing::TempDir;

bool Mentions(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class OptionSpelling : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    db_ = (*dir_ / "corpus.mocap").string();
    const std::string corpus = (*dir_ / "corpus").string();
    ASSERT_EQ(RunMocapdb({"generate", corpus, "--motions", "3", "--frames", "600"}).exit_code, 0);
    ASSERT_EQ(RunMocapdb({"import", db_, corpus}).exit_code, 0);
    std::vector<std::string> annotate = {"annotate", db_};
    for (const auto& file : testing::FilesUnder(corpus, ".eaf")) annotate.push_back(file.string());
    ASSERT_EQ(RunMocapdb(annotate).exit_code, 0);
    ASSERT_EQ(RunMocapdb({"features", db_}).exit_code, 0);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static CommandResult Run(const std::string& command, std::vector<std::string> extra) {
    std::vector<std::string> args = {command, db_};
    if (command == "select") {
      args.insert(args.end(), {"--after", "synth_0001@300", "--query", "Dribble=ForwardD"});
    } else if (command == "match") {
      args.insert(args.end(), {"--after", "synth_0001@60"});
    }
    args.insert(args.end(), extra.begin(), extra.end());
    return RunMocapdb(args);
  }
  // The choices of `select --json`: key, frames and distance, without the times.
  static std::string Choices(const CommandResult& result) {
    EXPECT_EQ(result.exit_code, 0) << result.err;
    Json json = ParseJson(result.out);
    auto line = [](const Json& choice) {
      return choice["key"].get<std::string>() + " " +
             std::to_string(choice["start_frame"].get<double>()) + ":" +
             std::to_string(choice["end_frame"].get<double>()) + " " +
             std::to_string(choice["distance"].get<double>()) + "\n";
    };
    if (!json.contains("choices")) return line(json);  // one choice, without --k
    std::string choices;
    for (size_t i = 0; i < json["choices"].size(); ++i) choices += line(json["choices"][i]);
    return choices;
  }
  static TempDir* dir_;
  static std::string db_;
};

TempDir* OptionSpelling::dir_ = nullptr;
std::string OptionSpelling::db_;

TEST_F(OptionSpelling, MatchTakesABudgetWithItsUnitAndTheOldMicroseconds) {
  CommandResult none = Run("match", {"--budget", "0us"});
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_TRUE(Mentions(none.err, "no frame found: --budget ran out")) << none.err;
  CommandResult old = Run("match", {"--budget-us", "0"});
  EXPECT_EQ(old.exit_code, 1);
  EXPECT_TRUE(Mentions(old.err, "warning: --budget-us 0 is now --budget 0us")) << old.err;
  EXPECT_TRUE(Mentions(old.err, "no frame found: --budget ran out")) << old.err;
  CommandResult ample = Run("match", {"--budget", "1.5s", "--k", "2", "--json"});
  EXPECT_EQ(ample.exit_code, 0) << ample.err;
  EXPECT_EQ(ParseJson(ample.out)["matches"].size(), 2u);
}

TEST_F(OptionSpelling, ABudgetWithoutAUnitIsAUsageErrorNamingTheOption) {
  for (const std::string command : {"match", "select", "query"}) {
    std::vector<std::string> extra = {"--budget", "500"};
    if (command == "query") extra.insert(extra.begin(), "Dribble=ForwardD");
    CommandResult result = Run(command, extra);
    EXPECT_EQ(result.exit_code, 2) << command;
    EXPECT_TRUE(Mentions(result.err, "--budget '500': expected a duration with its unit"))
        << command << ": " << result.err;
  }
}

TEST_F(OptionSpelling, QueryTakesABudgetWhereItTookTimeoutSeconds) {
  CommandResult budget = Run("query", {"Dribble=ForwardD", "--budget", "2s"});
  CommandResult timeout = Run("query", {"Dribble=ForwardD", "--timeout", "2"});
  EXPECT_EQ(budget.exit_code, 0) << budget.err;
  EXPECT_EQ(budget.out, timeout.out);
  EXPECT_EQ(budget.err, "");
  EXPECT_TRUE(Mentions(timeout.err, "warning: --timeout 2 is now --budget 2s")) << timeout.err;
}

TEST_F(OptionSpelling, SelectTakesKAsMatchDoesAndTheOldPickKStillRuns) {
  const std::string k = Choices(Run("select", {"--k", "3", "--json"}));
  CommandResult old = Run("select", {"--pick", "k=3", "--json"});
  EXPECT_EQ(Choices(old), k);
  EXPECT_TRUE(Mentions(old.err, "warning: --pick k=K is now --k K")) << old.err;
  EXPECT_EQ(std::count(k.begin(), k.end(), '\n'), 3);
  EXPECT_EQ(Choices(Run("select", {"--pick", "best", "--k", "3", "--json"})), k);
  CommandResult text = Run("select", {"--k", "3"});
  EXPECT_TRUE(Mentions(text.out, "pick k=3 (--k)\n")) << text.out;
}

TEST_F(OptionSpelling, SelectRefusesKWithFirst) {
  CommandResult result = Run("select", {"--pick", "first", "--k", "2"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_TRUE(Mentions(result.err, "--k goes with --pick best")) << result.err;
  EXPECT_EQ(Run("select", {"--k", "0"}).exit_code, 2);
}

TEST_F(OptionSpelling, SelectsBudgetReadsAsTheOldMicroseconds) {
  const std::string budget =
      Choices(Run("select", {"--pick", "best", "--budget", "100s", "--json"}));
  CommandResult old = Run("select", {"--pick", "best", "--budget-us", "100000000", "--json"});
  EXPECT_EQ(Choices(old), budget);
  EXPECT_TRUE(Mentions(old.err, "--budget-us 100000000 is now --budget 100000000us")) << old.err;
}

TEST_F(OptionSpelling, FrameRangesInTheOldOutputSpellingsReadAsAColonRange) {
  const CommandResult colon = RunMocapdb({"get", db_, "synth_0002", "--frames", "11:48"});
  ASSERT_EQ(colon.exit_code, 0) << colon.err;
  for (const char* old : {"[11, 48)", "11-48"}) {
    CommandResult result = RunMocapdb({"get", db_, "synth_0002", "--frames", old});
    EXPECT_EQ(result.exit_code, 0) << old << ": " << result.err;
    EXPECT_EQ(result.out, colon.out) << old;
  }
}

}  // namespace
}  // namespace mocapdb
