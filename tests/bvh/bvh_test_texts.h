// Small BVH texts shared by the format tests.
#pragma once

#include <string>

namespace mocapdb::testing {

// Two joints and an End Site; 2 frames. Line numbers matter to the error tests:
// line 5 is the root CHANNELS, line 17 "Frames: 2", lines 19 and 20 the frames.
inline constexpr const char* kMinimalBvh =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "  OFFSET 0 0 0\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
    "  JOINT Chest\n"
    "  {\n"
    "    OFFSET 0 10 0\n"
    "    CHANNELS 3 Zrotation Yrotation Xrotation\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 0 5 0\n"
    "    }\n"
    "  }\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: 0.0083333\n"
    "1 2 3 30 0 0 0 0 0\n"
    "4 5 6 0 90 0 0 0 45\n";

// `text` with the first occurrence of `from` replaced by `to`.
inline std::string Replace(std::string text, const std::string& from, const std::string& to) {
  size_t at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// `text` with every "\n" replaced by `line_break`.
inline std::string WithLineBreaks(const std::string& text, const std::string& line_break) {
  std::string out;
  for (char c : text) {
    if (c == '\n') {
      out += line_break;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace mocapdb::testing
