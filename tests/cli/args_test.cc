// The argument parser over CLI11 (presentation/args.h): the forms every
// subcommand accepts, the old spellings, and each way arguments can be wrong,
// with the message that names the option.
#include "presentation/args.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace mocapdb::cli {
namespace {

Args Declared() {
  Args args({"json", "force"}, {"frames", "key-prefix", "bias", "queries", "budget"});
  args.AllowMulti("queries");
  args.Rename("budget-us", "budget", "us");
  args.Rename("overwrite", "force");
  return args;
}

std::string ErrorOf(const std::vector<std::string>& argv) {
  Args args = Declared();
  Status status = args.Parse(argv);
  EXPECT_FALSE(status.ok());
  return std::string(status.message());
}

TEST(Args, PositionalFlagsAndBothValueFormsKeepTheirOrder) {
  Args args = Declared();
  ASSERT_TRUE(args.Parse({"db", "--json", "--frames", "1:3", "key", "--bias=0.5", "-"}).ok());
  EXPECT_EQ(args.positional(), (std::vector<std::string>{"db", "key", "-"}));
  EXPECT_TRUE(args.Has("json"));
  EXPECT_FALSE(args.Has("force"));
  EXPECT_EQ(args.Value("frames"), "1:3");
  EXPECT_EQ(args.Value("bias"), "0.5");
  EXPECT_FALSE(args.help());
}

TEST(Args, ARepeatedOptionKeepsEveryValueAndTheLastWins) {
  Args args = Declared();
  ASSERT_TRUE(args.Parse({"--frames", "1:2", "--frames=3:4"}).ok());
  EXPECT_EQ(args.Values("frames"), (std::vector<std::string>{"1:2", "3:4"}));
  EXPECT_EQ(args.Value("frames"), "3:4");
}

TEST(Args, AMultiOptionTakesItsValuesUpToTheNextOption) {
  Args args = Declared();
  ASSERT_TRUE(args.Parse({"db", "--queries", "A", "B", "--json", "--queries", "C"}).ok());
  EXPECT_EQ(args.Values("queries"), (std::vector<std::string>{"A", "B", "C"}));
  EXPECT_EQ(args.positional(), (std::vector<std::string>{"db"}));
}

TEST(Args, AValueMayLookLikeANumberOrAnOption) {
  Args args = Declared();
  ASSERT_TRUE(args.Parse({"--bias", "-0.5", "--key-prefix", "--json"}).ok());
  EXPECT_EQ(args.Value("bias"), "-0.5");
  EXPECT_EQ(args.Value("key-prefix"), "--json");
  EXPECT_FALSE(args.Has("json"));
}

TEST(Args, AnEmptyInlineValueIsEmptyAndTakesNothingAfterIt) {
  Args args = Declared();
  ASSERT_TRUE(args.Parse({"--key-prefix=", "db"}).ok());
  EXPECT_EQ(args.Value("key-prefix"), "");
  EXPECT_EQ(args.positional(), (std::vector<std::string>{"db"}));
}

TEST(Args, DoubleDashEndsTheOptions) {
  Args args = Declared();
  ASSERT_TRUE(args.Parse({"db", "--", "--json", "--nope"}).ok());
  EXPECT_EQ(args.positional(), (std::vector<std::string>{"db", "--json", "--nope"}));
  EXPECT_FALSE(args.Has("json"));
}

TEST(Args, HelpIsAcceptedAnywhere) {
  for (const char* help : {"--help", "-h"}) {
    Args args = Declared();
    ASSERT_TRUE(args.Parse({"db", help, "--json"}).ok());
    EXPECT_TRUE(args.help());
  }
}

TEST(Args, AnUnknownOptionNamesTheNearestKnownOne) {
  EXPECT_EQ(ErrorOf({"db", "--frams", "1:2"}), "unknown option --frams (did you mean '--frames'?)");
  EXPECT_EQ(ErrorOf({"--zzzzzz=3"}), "unknown option --zzzzzz");
}

TEST(Args, AMissingValueNamesItsOption) {
  EXPECT_EQ(ErrorOf({"db", "--frames"}), "--frames needs a value");
  EXPECT_EQ(ErrorOf({"db", "--queries"}), "--queries needs a value");
  EXPECT_EQ(ErrorOf({"db", "--budget-us"}), "--budget-us needs a value");
}

TEST(Args, AFlagGivenAValueIsRefused) {
  EXPECT_EQ(ErrorOf({"--json=x"}), "--json takes no value");
  EXPECT_EQ(ErrorOf({"--overwrite=no"}), "--overwrite takes no value");
}

TEST(Args, AnOldSpellingReadsAsTheNewOneAndIsListed) {
  Args args = Declared();
  ASSERT_TRUE(args.Parse({"--overwrite", "--budget-us", "500"}).ok());
  EXPECT_TRUE(args.Has("force"));
  EXPECT_EQ(args.Value("budget"), "500us");
  EXPECT_EQ(args.deprecated(), (std::vector<std::string>{"--overwrite is now --force",
                                                         "--budget-us 500 is now --budget 500us"}));
}

TEST(Args, OldAndNewSpellingsTogetherKeepTheirOrder) {
  Args args = Declared();
  ASSERT_TRUE(args.Parse({"--budget", "2ms", "--budget-us", "7"}).ok());
  EXPECT_EQ(args.Values("budget"), (std::vector<std::string>{"2ms", "7us"}));
}

TEST(OptionValues, ADurationCarriesItsUnit) {
  EXPECT_EQ(ParseDuration("500us", "--budget")->count(), 500.0);
  EXPECT_EQ(ParseDuration("2ms", "--budget")->count(), 2000.0);
  EXPECT_EQ(ParseDuration("1.5s", "--budget")->count(), 1.5e6);
  EXPECT_EQ(ParseDuration("0us", "--budget")->count(), 0.0);
  for (const char* bad : {"500", "2 ms", "-1s", "1e400s", "ms", "2h", ""}) {
    auto parsed = ParseDuration(bad, "--budget");
    ASSERT_FALSE(parsed.ok()) << bad;
    EXPECT_NE(parsed.status().message().find("--budget '" + std::string(bad) + "'"),
              std::string::npos)
        << parsed.status().message();
  }
}

TEST(OptionValues, WholeMicrosecondsRoundUpAndSaturate) {
  EXPECT_EQ(WholeMicroseconds(Microseconds(0.5)), 1u);
  EXPECT_EQ(WholeMicroseconds(Microseconds(3)), 3u);
  EXPECT_EQ(WholeMicroseconds(Microseconds(1.8e19)), uint64_t{INT64_MAX});
}

TEST(OptionValues, FrameRangesOfEveryOldSpellingReadAsColon) {
  for (const char* text : {"11:48", "[11, 48)", "[11,48)", "11-48"}) {
    auto range = ParseFrameRange(text, 100);
    ASSERT_TRUE(range.ok()) << text << ": " << range.status().message();
    EXPECT_EQ(range->begin, 11u) << text;
    EXPECT_EQ(range->end, 48u) << text;
  }
  EXPECT_EQ(ParseFrameRange("11-", 100)->end, 100u);
  EXPECT_FALSE(ParseFrameRange("11", 100).ok());
  EXPECT_FALSE(ParseFrameRange("[11, 48]", 100).ok());
  EXPECT_FALSE(ParseFrameRange("48-11", 100).ok());
}

}  // namespace
}  // namespace mocapdb::cli
