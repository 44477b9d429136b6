// Hostile options and inputs of features, match and synthesize (issue 29): a
// schema that is a device or a FIFO, schema weights and bindings that would
// break every later match, biases and budgets out of range, paths too long
// for the default length, and options whose arithmetic overflows. Each is
// refused with a message that says why, or gives a result; none hangs.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/test_support.h"

namespace mocapdb {
namespace {

using testing::CommandResult;
using testing::RunMocapdb;
using testing::TempDir;
using testing::WriteFileOrDie;

class HostileOptions : public ::testing::Test {
 protected:
  void SetUp() override {
    corpus_ = (dir_ / "corpus").string();
    db_ = (dir_ / "m.mocap").string();
    out_ = (dir_ / "out.bvh").string();
    ASSERT_EQ(RunMocapdb({"generate", corpus_, "--motions", "2", "--frames", "600"}).exit_code, 0);
    auto imported = RunMocapdb({"import", db_, corpus_});
    ASSERT_EQ(imported.exit_code, 0) << imported.err;
  }
  CommandResult Match(std::vector<std::string> extra) {
    std::vector<std::string> args = {"match", db_, "--after", "synth_0001@60"};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunMocapdb(args);
  }
  CommandResult Synthesize(const std::string& path, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"synthesize", db_,  "--start", "synth_0001",
                                     "--path",     path, "--out",   out_};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunMocapdb(args);
  }
  TempDir dir_;
  std::string corpus_, db_, out_;
};

TEST_F(HostileOptions, ASchemaThatIsADeviceOrAFifoIsRefusedUnread) {
  auto zero = RunMocapdb({"features", db_, "--schema", "/dev/zero"}, {.seconds = 60});
  EXPECT_EQ(zero.exit_code, 1);
  EXPECT_NE(zero.err.find("/dev/zero: is a character device, not a regular file"),
            std::string::npos)
      << zero.err;
  const std::string fifo = (dir_ / "schema.fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto blocked = RunMocapdb({"features", db_, "--schema", fifo}, {.seconds = 60});
  EXPECT_EQ(blocked.exit_code, 1);  // 142 (SIGALRM) if it blocked on the FIFO
  EXPECT_NE(blocked.err.find("schema.fifo: is a FIFO, not a regular file"), std::string::npos)
      << blocked.err;
}

TEST_F(HostileOptions, SchemaWeightsBeyondTheLimitAreRefusedAtTheirLine) {
  const std::string schema = (dir_ / "heavy.schema").string();
  WriteFileOrDie(schema,
                 "# heavy\nfeature a position left_foot 0 1\nfeature b velocity hips 0 1e300\n");
  auto result = RunMocapdb({"features", db_, "--schema", schema});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("heavy.schema:3:27: a weight must be between 0 and 1e6"),
            std::string::npos)
      << result.err;
  // The stored features are untouched: match still works.
  EXPECT_EQ(Match({}).exit_code, 0);
}

TEST_F(HostileOptions, ABindingFailureQuotingControlBytesIsEscaped) {
  const std::string schema = (dir_ / "hostile.schema").string();
  WriteFileOrDie(schema, "joint left_foot Left\x1b[2JFoot\nfeature a position left_foot 0 1\n");
  auto result = RunMocapdb({"features", db_, "--schema", schema});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("Left\\x1B[2JFoot"), std::string::npos) << result.err;
  EXPECT_EQ(result.err.find('\x1b'), std::string::npos);
}

TEST_F(HostileOptions, BiasesThatAreNotFiniteOrHugeAreUsageErrors) {
  for (const char* bias : {"nan", "inf", "-inf", "1e30", "-2e6"}) {
    auto match = Match({"--bias", bias});
    EXPECT_EQ(match.exit_code, 2) << bias;
    EXPECT_NE(match.err.find("--bias: the continuation bias must be a finite number from -1e6"),
              std::string::npos)
        << match.err;
    auto synthesized = Synthesize("0,0 0,50", {"--bias", bias});
    EXPECT_EQ(synthesized.exit_code, 2) << bias;
    EXPECT_NE(synthesized.err.find("--bias: the continuation bias"), std::string::npos);
  }
  EXPECT_EQ(Match({"--bias", "1e6"}).exit_code, 0);
}

TEST_F(HostileOptions, TheLargestBudgetIsNoLimitAndEmptyResultsSayWhy) {
  // The old spelling in microseconds and the new one with its unit, each at its largest.
  for (std::vector<std::string> largest :
       {std::vector<std::string>{"--budget-us", "18446744073709551615"},
        std::vector<std::string>{"--budget", "1e300s"}}) {
    largest.insert(largest.end(), {"--k", "2"});
    auto unlimited = Match(largest);
    EXPECT_EQ(unlimited.exit_code, 0) << unlimited.err;
    EXPECT_NE(unlimited.out.find("synth_000"), std::string::npos) << unlimited.out;
    EXPECT_EQ(unlimited.out.find("budget exhausted"), std::string::npos) << unlimited.out;
  }

  auto no_time = Match({"--budget", "0us"});
  EXPECT_EQ(no_time.exit_code, 1);
  EXPECT_NE(no_time.err.find("no frame found: --budget ran out"), std::string::npos) << no_time.err;
  auto no_candidate = Match({"--end-margin", "4294967295", "--json"});
  EXPECT_EQ(no_candidate.exit_code, 1);
  EXPECT_NE(no_candidate.err.find("no frame found: no candidate frame is left"), std::string::npos)
      << no_candidate.err;
}

TEST_F(HostileOptions, APathLongerThanTheDefaultLimitAsksForMaxFrames) {
  auto long_path = Synthesize("0,0 100000000,0");
  EXPECT_EQ(long_path.exit_code, 1);
  EXPECT_NE(long_path.err.find("more than the 500000 made without a frame limit; give max_frames "
                               "(--max-frames)"),
            std::string::npos)
      << long_path.err;
  EXPECT_FALSE(std::filesystem::exists(out_));
  // With --max-frames the same path is followed that far.
  auto capped = Synthesize("0,0 100000000,0", {"--max-frames", "300", "--json"});
  ASSERT_EQ(capped.exit_code, 0) << capped.err;
  EXPECT_NE(capped.out.find("\"frame_count\":300,"), std::string::npos) << capped.out;
  EXPECT_NE(capped.out.find("\"reached_end\":false"), std::string::npos) << capped.out;

  auto far = Synthesize("0,0 1e308,0", {"--force"});
  EXPECT_EQ(far.exit_code, 1);
  EXPECT_NE(far.err.find("--path: point 2 is farther than 1e9 units"), std::string::npos)
      << far.err;
}

TEST_F(HostileOptions, OutOfMemoryNamesTheCommandAndItsFiles) {
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer maps terabytes of shadow memory at start: under a 1 GiB address space the
  // instrumented command cannot start at all. The Release build runs this test.
  GTEST_SKIP() << "not under AddressSanitizer: it cannot run under an address-space limit";
#endif
  // Asked for: --max-frames beyond the default limit, under a 1 GiB address space.
  auto result = RunMocapdb({"synthesize", db_, "--start", "synth_0001", "--path", "0,0 100000000,0",
                            "--max-frames", "4000000000", "--out", out_},
                           {.seconds = 300, .address_space_bytes = uint64_t{1} << 30});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("mocapdb synthesize: out of memory running `mocapdb synthesize " + db_ +
                            " --start synth_0001"),
            std::string::npos)
      << result.err;
  EXPECT_FALSE(std::filesystem::exists(out_));
}

TEST_F(HostileOptions, HalfLivesAndSearchIntervalsWhoseArithmeticOverflowsAreUsageErrors) {
  auto short_halflife = Synthesize("0,0 0,50", {"--blend-halflife", "1e-300"});
  EXPECT_EQ(short_halflife.exit_code, 2);
  EXPECT_NE(short_halflife.err.find("the blend half-life must be in [0.001, 60] s, not 1e-300"),
            std::string::npos)
      << short_halflife.err;
  auto long_interval = Synthesize("0,0 0,50", {"--search-every", "1e300"});
  EXPECT_EQ(long_interval.exit_code, 2);
  EXPECT_NE(long_interval.err.find("the search interval must be in (0, 60] s, not 1e+300"),
            std::string::npos)
      << long_interval.err;
  EXPECT_FALSE(std::filesystem::exists(out_));
}

}  // namespace
}  // namespace mocapdb
