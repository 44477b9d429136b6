#include "base/number.h"

#include <gtest/gtest.h>

#include <string>

namespace mocapdb {
namespace {

// The parsed value and how many characters were used, or -1 if rejected.
std::pair<double, long> Parse(const std::string& text) {
  double value = 0.0;
  const char* stop = ParseNumber(text.data(), text.data() + text.size(), &value);
  return {value, stop == nullptr ? -1 : stop - text.data()};
}

TEST(ParseNumber, LeadingDotAndSignSpellings) {
  EXPECT_EQ(Parse(".0083333"), (std::pair<double, long>{0.0083333, 8}));
  EXPECT_EQ(Parse("-.5"), (std::pair<double, long>{-0.5, 3}));
  EXPECT_EQ(Parse("+1.5"), (std::pair<double, long>{1.5, 4}));
  EXPECT_EQ(Parse("+.25"), (std::pair<double, long>{0.25, 4}));
  EXPECT_EQ(Parse("1."), (std::pair<double, long>{1.0, 2}));
}

TEST(ParseNumber, ScientificAndNegativeZero) {
  EXPECT_EQ(Parse("1.5e-07"), (std::pair<double, long>{1.5e-07, 7}));
  EXPECT_EQ(Parse("-4.0020632E-7"), (std::pair<double, long>{-4.0020632E-7, 13}));
  auto [zero, used] = Parse("-0.00000");
  EXPECT_EQ(used, 8);
  EXPECT_TRUE(std::signbit(zero));
}

// std::from_chars itself: a leading '+' is refused, a leading '.' accepted
// (libstdc++ 12). ParseNumber relies on both facts.
TEST(ParseNumber, FromCharsFactsItReliesOn) {
  double value = 0.0;
  std::string plus = "+1";
  EXPECT_NE(std::from_chars(plus.data(), plus.data() + plus.size(), value).ec, std::errc());
  std::string dot = ".5";
  auto result = std::from_chars(dot.data(), dot.data() + dot.size(), value);
  EXPECT_EQ(result.ec, std::errc());
  EXPECT_EQ(value, 0.5);
}

TEST(ParseNumber, StopsAtGluedNumber) {
  EXPECT_EQ(Parse("0.0-7.5"), (std::pair<double, long>{0.0, 3}));
}

TEST(ParseNumber, RejectsNonFiniteAndNonDecimal) {
  for (const char* bad : {"", "+", "-", ".", "-.", "+-1", "nan", "NAN", "-nan", "inf", "-inf",
                          "Infinity", "1e400", "-1e400", "abc", "e5", " 1"}) {
    EXPECT_EQ(Parse(bad).second, -1) << "'" << bad << "'";
  }
  EXPECT_EQ(Parse("0x1p3").second, 1);  // "0", then the caller sees 'x'
}

TEST(ParseUnsignedInteger, DigitsOnlyAndOverflowRefused) {
  uint64_t value = 0;
  std::string ok = "99999999999";
  EXPECT_EQ(ParseUnsignedInteger(ok.data(), ok.data() + ok.size(), &value), ok.data() + ok.size());
  EXPECT_EQ(value, 99999999999u);
  for (std::string bad : {"", "-1", "+1", "99999999999999999999999"}) {
    EXPECT_EQ(ParseUnsignedInteger(bad.data(), bad.data() + bad.size(), &value), nullptr) << bad;
  }
}

}  // namespace
}  // namespace mocapdb
