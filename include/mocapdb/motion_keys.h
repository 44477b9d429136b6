// The key rule: which motion key a file gets (spec/keys.md).
//
// A file found under a directory argument is keyed by its path relative to
// that directory, without the extension, with '/' between the parts
// ("subject01/walk"); a file named on the command line is keyed by its stem
// ("walk"). KeyFrom::kStem and KeyFrom::kPath force one rule for both, and a
// prefix is put in front of every key. `mocapdb import` and `mocapdb annotate`
// use the same rule, so an .eaf beside its .bvh in one tree annotates it.
#pragma once

#include <filesystem>
#include <string>

#include "mocapdb/status.h"

namespace mocapdb {

enum class KeyFrom {
  kAuto,  // relative path under a directory argument, stem for a named file
  kStem,  // always the file stem
  kPath,  // always the path: relative to its directory argument, or as named
};

struct KeyRule {
  KeyFrom from = KeyFrom::kAuto;
  std::string prefix;  // put before every key as given (add the '/' yourself)
};

// "auto", "stem" or "path"; anything else is InvalidArgument.
Result<KeyFrom> ParseKeyFrom(std::string_view text);

// The key of `file`. `root` is the directory argument it was found under, or
// empty when the file was named directly. Paths are taken lexically (no
// symlink is resolved); "./" parts and a leading "/" are dropped from a path
// key, and ".." parts are kept as they are.
std::string MotionKeyFor(const std::filesystem::path& file, const std::filesystem::path& root,
                         const KeyRule& rule);

}  // namespace mocapdb
