#include "query/query_parser.h"

#include <gtest/gtest.h>

#include "mocapdb/phase_query.h"
#include "tests/query/phase_test_support.h"

namespace mocapdb {
namespace {

using testing::MakeIndex;

testing::TestIndex Vocabulary() {
  return MakeIndex({
      {"006_01", "Dribble", "ForwardD", 0, 100},
      {"006_01", "Dribble", "BackwardD", 100, 200},
      {"006_01", "Hand", "Rhand", 10, 90},
      {"006_02", "Person1 (Utterance)", "yes", 0, 10},
      {"006_02", "words-timesub", "brown", 0, 10},
      {"006_02", "Global error[bodyPart]", "BothArms", 0, 10},
      {"006_02", "Notes", "", 0, 10},
  });
}

std::string Canonical(std::string_view text) {
  auto tree = ParseQueryText(text);
  EXPECT_TRUE(tree.ok()) << tree.status().ToString();
  return tree.ok() ? FormatQuery(**tree) : "";
}

std::string ErrorOf(std::string_view text, const PhaseIndex& index) {
  auto query = PhaseQuery::Parse(text, index);
  EXPECT_FALSE(query.ok()) << text;
  return query.ok() ? "" : std::string(query.status().message());
}

TEST(QueryParser, PrecedenceIsThenOverAndOverOr) {
  EXPECT_EQ(Canonical("A | B & C then D"), "A | B & C then D");
  EXPECT_EQ(Canonical("(A | B) & C"), "(A | B) & C");
  EXPECT_EQ(Canonical("A & (B then C)"), "A & B then C");
  EXPECT_EQ(Canonical("(A & B) then C"), "(A & B) then C");
}

TEST(QueryParser, ParsesEveryForm) {
  EXPECT_EQ(Canonical("Dribble=ForwardD"), "Dribble=ForwardD");
  EXPECT_EQ(Canonical("  ForwardD  "), "ForwardD");
  EXPECT_EQ(Canonical("\"Person1 (Utterance)\"=yes"), "\"Person1 (Utterance)\"=yes");
  EXPECT_EQ(Canonical("words-timesub=brown"), "words-timesub=brown");
  EXPECT_EQ(Canonical("Global_error[bodyPart]=BothArms"), "\"Global_error[bodyPart]\"=BothArms");
  EXPECT_EQ(Canonical("\"Global error\"[bodyPart]=BothArms"),
            "\"Global error[bodyPart]\"=BothArms");
  EXPECT_EQ(Canonical("A then[<=500ms] B"), "A then[<=500ms] B");
  EXPECT_EQ(Canonical("A then[1.5s] B"), "A then[<=1500ms] B");
  EXPECT_EQ(Canonical("A then B"), "A then B");
  EXPECT_EQ(Canonical("A{>=200ms}"), "A{>=200ms}");
  EXPECT_EQ(Canonical("A{>200ms,<1s}"), "A{>=200.001ms,<=999.999ms}");
  EXPECT_EQ(Canonical("(A & B){<=2s}"), "(A & B){<=2000ms}");
  EXPECT_EQ(Canonical("A & key=006_02"), "A & key in (006_02)");
  EXPECT_EQ(Canonical("key in (006_01, \"x y\") & A & B"), "A & B & key in (006_01, \"x y\")");
  EXPECT_EQ(Canonical("Notes=\"\""), "Notes=\"\"");
  EXPECT_EQ(Canonical("\"then\" then \"key\""), "\"then\" then \"key\"");
  EXPECT_EQ(Canonical("\"a\\\"b\"=c"), "\"a\\\"b\"=c");
}

TEST(QueryParser, FormatParsesBackToTheSameTree) {
  for (const char* text :
       {"A | B & C then D", "(A | B) & C{>=1ms}", "(A & key=k) & B", "X & key in (a, b) | Y",
        "A then[<=0ms] (B | C)", "\"x\"[y]=z & w", "(A then B) then C", "A then (B then C)"}) {
    const std::string once = Canonical(text);
    EXPECT_EQ(Canonical(once), once) << text;
  }
}

TEST(QueryParser, SyntaxErrorsPointAtTheColumn) {
  auto error = ParseQueryText("Dribble=ForwardD &");
  ASSERT_FALSE(error.ok());
  EXPECT_EQ(error.status().message(),
            "query:1:19: expected a channel or value name, found the end\n"
            "  Dribble=ForwardD &\n"
            "                    ^");
  error = ParseQueryText("(A & B");
  ASSERT_FALSE(error.ok());
  EXPECT_NE(error.status().message().find("query:1:7: expected ')'"), std::string_view::npos);
  error = ParseQueryText("A{=3ms}");
  ASSERT_FALSE(error.ok());
  EXPECT_NE(error.status().message().find("query:1:3:"), std::string_view::npos);
  error = ParseQueryText("A then[<=3parsecs] B");
  ASSERT_FALSE(error.ok());
  EXPECT_NE(error.status().message().find("unknown duration unit"), std::string_view::npos);
  error = ParseQueryText("\"open");
  ASSERT_FALSE(error.ok());
  EXPECT_NE(error.status().message().find("unterminated"), std::string_view::npos);
  EXPECT_FALSE(ParseQueryText("").ok());
  EXPECT_FALSE(ParseQueryText("A B").ok());
  EXPECT_FALSE(ParseQueryText("key=006_01").ok());
  EXPECT_FALSE(ParseQueryText("A then key=1").ok());
  EXPECT_FALSE(ParseQueryText("Track[attr]").ok());
}

TEST(QueryParser, ColumnsCountCharactersNotBytes) {
  auto error = ParseQueryText("Ästhetik=ö )");
  ASSERT_FALSE(error.ok());
  EXPECT_NE(error.status().message().find("query:1:12: unexpected ')'"), std::string_view::npos)
      << error.status().message();
}

TEST(QueryParser, HostileQueriesAreRefused) {
  EXPECT_FALSE(ParseQueryText(std::string(100000, '(') + "A").ok());
  EXPECT_FALSE(ParseQueryText(std::string(kMaxQueryBytes + 1, 'A')).ok());
  std::string long_chain = "A";
  for (int i = 0; i < 1000; ++i) long_chain += " & A";
  EXPECT_TRUE(ParseQueryText(long_chain).ok());
}

TEST(QueryNames, UnknownNamesSuggestTheNearest) {
  const auto vocabulary = Vocabulary();
  const PhaseIndex& index = vocabulary.index;
  EXPECT_EQ(ErrorOf("Dribble=ForwardX", index),
            "query:1:9: unknown value 'ForwardX' on channel 'Dribble'; did you mean "
            "'ForwardD'?\n  Dribble=ForwardX\n          ^");
  EXPECT_NE(ErrorOf("Dribbel=ForwardD", index)
                .find("unknown channel 'Dribbel'; did you mean "
                      "'Dribble'?"),
            std::string::npos);
  EXPECT_NE(ErrorOf("Hand=Rhand & forwardd", index)
                .find("query:1:14: unknown value 'forwardd' "
                      "(on any channel); did you mean "
                      "'ForwardD'?"),
            std::string::npos);
  EXPECT_NE(ErrorOf("Dribble", index).find("'Dribble' is a channel, not a value"),
            std::string::npos);
  EXPECT_NE(ErrorOf("ForwardD & key=006_2", index)
                .find("no phases for motion key '006_2'; did "
                      "you mean '006_02'?"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("Zebra", index).find("did you mean"), std::string::npos);
}

TEST(QueryNames, QuotedAndQualifiedNamesResolve) {
  const auto vocabulary = Vocabulary();
  const PhaseIndex& index = vocabulary.index;
  for (const char* text : {"\"Person1 (Utterance)\"=yes", "words-timesub=brown",
                           "\"Global error\"[bodyPart]=BothArms", "Notes=\"\"", "\"\""}) {
    auto query = PhaseQuery::Parse(text, index);
    ASSERT_TRUE(query.ok()) << text << ": " << query.status().ToString();
    auto hits = Evaluate(index, *query);
    ASSERT_TRUE(hits.ok());
    EXPECT_EQ(hits->size(), 1u) << text;
  }
}

TEST(QueryNames, BuilderNamesAreCheckedWhenRun) {
  const auto vocabulary = Vocabulary();
  auto hits = Evaluate(vocabulary.index, PhaseQuery::Phase("Dribble", "Forward"));
  ASSERT_FALSE(hits.ok());
  EXPECT_EQ(hits.status().message(),
            "unknown value 'Forward' on channel 'Dribble'; did you mean 'ForwardD'?");
  auto unknown_key = Evaluate(vocabulary.index, PhaseQuery::Value("ForwardD").InKeys({"zzz"}));
  ASSERT_TRUE(unknown_key.ok());
  EXPECT_TRUE(unknown_key->empty());
}

TEST(QueryNames, EmptyIndexSaysToAnnotateFirst) {
  const PhaseIndex empty;
  EXPECT_NE(ErrorOf("Dribble=ForwardD", empty).find("the database has no phases"),
            std::string::npos);
}

}  // namespace
}  // namespace mocapdb
