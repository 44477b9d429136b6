// The tests' JSON reader (strict_json.h) refuses what the commands' --json
// must never print, so a test that reads an output through it also checks it.
#include "tests/cli/strict_json.h"

#include <gtest/gtest.h>

#include <string>

namespace mocapdb::testing {
namespace {

TEST(StrictJson, ReadsAValidDocument) {
  std::string error;
  const Json json =
      ParseStrictJson(R"( {"a": [1, -0.5e3, "\u00e9\n"], "b": {"a": null}} )", &error);
  EXPECT_EQ(error, "");
  EXPECT_EQ(json.at("a").at(1).get<double>(), -500);
  EXPECT_EQ(json.at("a").at(2).get<std::string>(), "\xc3\xa9\n");
  EXPECT_TRUE(json.at("b").at("a").is_null());
}

TEST(StrictJson, RefusesANameTwiceInOneObject) {
  std::string error;
  EXPECT_FALSE(IsStrictJson(R"({"key": 1, "frames": 2, "key": 3})", &error));
  EXPECT_EQ(error, "the name \"key\" twice in one object");
  EXPECT_FALSE(IsStrictJson(R"([{"a": {"b": 1, "b": 2}}])", &error));
  // The same name in two objects, nested or side by side, is fine.
  EXPECT_TRUE(IsStrictJson(R"({"a": {"a": 1}, "b": [{"a": 1}, {"a": 2}]})", &error)) << error;
}

TEST(StrictJson, RefusesWhatRfc8259Forbids) {
  for (const std::string text :
       {"{\"a\": 1,}", "[01]", "[1.]", "[.5]", "[+1]", "[NaN]", "[Infinity]", "{'a': 1}",
        "[\"\\x41\"]", "[\"tab\there\"]", "[\"\xff\"]", "[\"\xc0\xaf\"]", "[\"\xed\xa0\x80\"]",
        "[\"\\ud800\"]", "[1] [2]", "", "[1"}) {
    std::string error;
    EXPECT_FALSE(IsStrictJson(text, &error)) << text;
    EXPECT_NE(error, "") << text;
  }
}

}  // namespace
}  // namespace mocapdb::testing
