// The stored pose index through the command (spec/features.md section 7):
// `import` and `features` store it, `match` maps it without a note, `rm` keeps
// it current, a damaged one makes `match` fail naming the file and section
// until `check --repair` rebuilds it, and a schema's cost groups reach `match
// --json` and `--explain` without recomputing any feature.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/test_support.h"

// A namespace of its own: under the unity build other command tests' helpers
// share the translation unit.
namespace mocapdb::stored_index_commands_test {
namespace {

using testing::RunMocapdb;
using testing::TempDir;

class StoredIndexCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    corpus_ = (dir_ / "corpus").string();
    db_ = (dir_ / "m.mocap").string();
    ASSERT_EQ(RunMocapdb({"generate", corpus_, "--motions", "4", "--frames", "400"}).exit_code, 0);
    auto imported = RunMocapdb({"import", db_, corpus_});
    ASSERT_EQ(imported.exit_code, 0) << imported.err;
  }
  testing::CommandResult Match(std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"match", db_, "--after", "synth_0002@100"};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunMocapdb(args);
  }
  TempDir dir_;
  std::string corpus_, db_;
};

TEST_F(StoredIndexCommands, ImportStoresTheIndexAndFeaturesReusesEveryUnchangedMotion) {
  auto match = Match();
  ASSERT_EQ(match.exit_code, 0) << match.err;
  EXPECT_EQ(match.err.find("note:"), std::string::npos) << match.err;
  auto features = RunMocapdb({"features", db_});
  ASSERT_EQ(features.exit_code, 0) << features.err;
  EXPECT_NE(features.out.find("pose index stored: 0 motions read again, 4 unchanged\n"),
            std::string::npos)
      << features.out;
  auto removed = RunMocapdb({"rm", db_, "synth_0004"});
  ASSERT_EQ(removed.exit_code, 0) << removed.err;
  match = Match({"--k", "1000"});
  ASSERT_EQ(match.exit_code, 0) << match.err;
  EXPECT_EQ(match.err.find("note:"), std::string::npos) << match.err;
  EXPECT_EQ(match.out.find("synth_0004@"), std::string::npos);
}

TEST_F(StoredIndexCommands, ADamagedIndexFailsMatchUntilCheckRepairRebuildsIt) {
  std::string bytes = testing::ReadFileOrDie(db_);
  const size_t at = bytes.rfind("MCDBPIDX");
  ASSERT_NE(at, std::string::npos);
  bytes[at + 200] ^= 0x04;  // inside the motion table, covered by the metadata checksum
  testing::WriteFileOrDie(db_, bytes);
  auto damaged = Match();
  EXPECT_EQ(damaged.exit_code, 1);
  EXPECT_NE(damaged.err.find(db_ + ": section features.pose-index: offset "), std::string::npos)
      << damaged.err;
  auto checked = RunMocapdb({"check", db_});
  EXPECT_EQ(checked.exit_code, 1);
  EXPECT_NE(checked.out.find("'features.pose-index'): checksum mismatch"), std::string::npos)
      << checked.out;
  auto repaired = RunMocapdb({"check", db_, "--repair"});
  EXPECT_EQ(repaired.exit_code, 0) << repaired.out << repaired.err;
  EXPECT_NE(repaired.out.find("repaired: the stored pose index was damaged: rebuilt"),
            std::string::npos)
      << repaired.out;
  auto match = Match();
  ASSERT_EQ(match.exit_code, 0) << match.err;
  EXPECT_EQ(match.err.find("note:"), std::string::npos) << match.err;
}

TEST_F(StoredIndexCommands, CostGroupsReachMatchWithoutRecomputingFeatures) {
  const std::string schema = (dir_ / "grouped.schema").string();
  std::string text =
      "feature left_foot_position position left_foot 0 1\n"
      "feature right_foot_position position right_foot 0 1\n"
      "feature left_foot_velocity velocity left_foot 0 1\n"
      "feature right_foot_velocity velocity right_foot 0 1\n"
      "feature hip_velocity velocity hips 0 1\n"
      "feature trajectory_position_0.33 trajectory hips 0.333333 1\n"
      "feature trajectory_position_0.67 trajectory hips 0.666667 1\n"
      "feature trajectory_position_1.00 trajectory hips 1 1\n"
      "feature trajectory_direction_0.33 direction - 0.333333 1\n"
      "feature trajectory_direction_0.67 direction - 0.666667 1\n"
      "feature trajectory_direction_1.00 direction - 1 1\n"
      "group feet left_foot_position right_foot_position left_foot_velocity "
      "right_foot_velocity\n"
      "group trajectory trajectory_position_0.33 trajectory_position_0.67 "
      "trajectory_position_1.00\n";
  testing::WriteFileOrDie(schema, text);
  auto features = RunMocapdb({"features", db_, "--schema", schema});
  ASSERT_EQ(features.exit_code, 0) << features.err;
  // The default schema's features with groups: nothing is recomputed.
  EXPECT_NE(features.out.find("features of 0 motions computed, 4 kept"), std::string::npos)
      << features.out;
  auto match = Match({"--json", "--k", "2"});
  ASSERT_EQ(match.exit_code, 0) << match.err;
  EXPECT_NE(match.out.find("\"groups\":[{\"group\":\"feet\",\"cost\":"), std::string::npos)
      << match.out;
  EXPECT_NE(match.out.find("{\"group\":\"other\",\"cost\":"), std::string::npos) << match.out;
  auto explained = Match({"--explain", "--k", "1"});
  ASSERT_EQ(explained.exit_code, 0) << explained.err;
  EXPECT_NE(explained.out.find("  group trajectory "), std::string::npos) << explained.out;
}

}  // namespace
}  // namespace mocapdb::stored_index_commands_test
