// The commands' --json output as the tests read it: nlohmann-json, strictly.
// nlohmann's parser accepts exactly RFC 8259's grammar (no NaN, no trailing
// comma, no leading zero, only the standard escapes, no raw control character,
// well-formed UTF-8, no lone surrogate); what it lets through, a name twice in
// one object (RFC 8259 section 4: names SHOULD be unique, and the commands
// promise it, spec/cli.md), is refused here by a parser callback that keeps
// the names of every open object.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace mocapdb::testing {

using Json = nlohmann::json;

// The one JSON value of `text` (white space around it allowed), or, with
// *error set to the byte offset and the reason, a null value.
inline Json ParseStrictJson(std::string_view text, std::string* error) {
  std::vector<std::set<std::string>> open_objects;
  std::string duplicate;
  auto unique_names = [&](int, Json::parse_event_t event, Json& parsed) {
    if (event == Json::parse_event_t::object_start) open_objects.emplace_back();
    if (event == Json::parse_event_t::object_end) open_objects.pop_back();
    if (event == Json::parse_event_t::key && duplicate.empty() &&
        !open_objects.back().insert(parsed.get<std::string>()).second) {
      duplicate = parsed.get<std::string>();
    }
    return true;
  };
  try {
    Json value = Json::parse(text, unique_names);
    if (duplicate.empty()) return value;
    *error = "the name \"" + duplicate + "\" twice in one object";
  } catch (const Json::parse_error& e) {
    *error = e.what();
  }
  return nullptr;
}

// The strict JSON value of a command's output; a test failure naming the
// reason (and a null value) when it is not one.
inline Json ParseJson(std::string_view text) {
  std::string error;
  Json value = ParseStrictJson(text, &error);
  EXPECT_TRUE(error.empty()) << error << "\n" << text;
  return value;
}

// True if `text` is one strict JSON value; otherwise false, with the reason in *error.
inline bool IsStrictJson(std::string_view text, std::string* error) {
  error->clear();
  ParseStrictJson(text, error);
  return error->empty();
}

}  // namespace mocapdb::testing
