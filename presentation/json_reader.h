// A small JSON reader (RFC 8259) for files the commands read back, such as
// the transitions sidecar (spec/path-synthesis.md section 3): the whole text
// into a tree of values. Strict: one value, no trailing commas or comments;
// nesting limited to 64 levels so that hostile input cannot exhaust the stack.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/status.h"

namespace mocapdb::cli {

struct JsonValue {
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject };
  Kind kind = Kind::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<JsonValue> array;
  std::map<std::string, JsonValue, std::less<>> object;

  // The member `key` of an object, or nullptr.
  const JsonValue* Find(std::string_view key) const;
};

// InvalidArgument naming `source` and the byte offset of the first error.
Result<JsonValue> ParseJson(std::string_view text, std::string_view source);

}  // namespace mocapdb::cli
