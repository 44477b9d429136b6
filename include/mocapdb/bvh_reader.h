// Reads BVH text into a Skeleton and a Motion in one pass over the bytes.
//
// Accepts every dialect quirk listed in spec/bvh.md (forests, 0 to 6 channels
// in any order on any joint, End Site/End site with or without a name, CRLF,
// CR, tabs, scientific and leading-dot numbers, a Frames: count that disagrees
// with the data, no final newline, Frame Time: 0). Errors carry
// "name:line:column: message". Memory is bounded by the input: nothing is
// allocated from a declared count before the data is there.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/motion.h"
#include "mocapdb/status.h"

namespace mocapdb {

struct BvhReadOptions {
  // Names the input in messages ("006_02.bvh:41:17: ..."); usually the path.
  std::string source_name = "<bvh>";
  // Limits (see spec/bvh.md); passing one is a clean error.
  size_t max_joints = 100000;
  size_t max_depth = 1000;
  // ReadBvhFile: a larger file (or one that is not a regular file) is refused
  // before anything is allocated (format/input_file.h).
  uint64_t max_file_bytes = uint64_t{4} << 30;
};

struct BvhDocument {
  Motion motion;
  // Non-fatal findings, each "name:line:column: message" (e.g. a Frames: count
  // that disagrees with the data lines present).
  std::vector<std::string> warnings;
};

// Parses a whole BVH text.
Result<BvhDocument> ReadBvh(std::string_view text, const BvhReadOptions& options = {});

// Reads and parses a file; source_name defaults to the path.
Result<BvhDocument> ReadBvhFile(const std::string& path, BvhReadOptions options = {});

}  // namespace mocapdb
