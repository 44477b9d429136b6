// The input files of an import or annotate command line, with their keys.
//
// Each argument is a file or a directory. A directory is walked recursively
// for files whose extension is one of `extensions` (case-insensitive);
// symbolic links to directories are not followed (a link cycle cannot loop),
// links to files are. Every argument or entry that cannot be used is reported
// as a problem with its path and the reason (missing, unreadable directory,
// broken or looping link, a device or FIFO, not a regular file) and the walk
// goes on: one bad path never hides the good ones. Nothing here throws.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/motion_keys.h"

namespace mocapdb {

struct InputFile {
  std::filesystem::path path;
  std::string key;     // from the KeyRule
  uint64_t bytes = 0;  // the file's size when collected
};

struct InputProblem {
  std::string path;
  std::string reason;  // "no such file or directory", "not a regular file (a device)", ...
  std::string Message() const { return path + ": " + reason; }
};

struct InputSet {
  std::vector<InputFile> files;  // in argument order; each directory's files sorted by path
  std::vector<InputProblem> problems;
};

// REQUIRES: extensions are lower case with the dot (".bvh").
InputSet CollectInputFiles(const std::vector<std::string>& arguments,
                           std::span<const std::string_view> extensions, const KeyRule& rule);

// One message per key that two inputs share: "key 'walk' of b/walk.bvh is
// also the key of a/walk.bvh". Empty when all keys are distinct.
std::vector<std::string> KeyCollisions(const std::vector<InputFile>& files);

}  // namespace mocapdb
