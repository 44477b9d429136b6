#include "mocapdb/layout.h"

#include <algorithm>
#include <cctype>
#include <charconv>

#include "engine/motion_geometry.h"

namespace mocapdb {
namespace {

std::string Lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

Result<uint32_t> ParseBlockSize(std::string_view text, std::string_view whole) {
  uint32_t value = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value == 0) {
    return Status::InvalidArgument("access mode '" + std::string(whole) +
                                   "': the block size must be a positive integer");
  }
  return value;
}

// "0.01cm", "3u": a positive finite number and one of the unit names of
// spec/interchange.md section 2, or u (the skeleton's units).
Result<Length> ParseLength(std::string_view text, std::string_view whole) {
  static constexpr struct {
    const char* name;
    double metres;
  } kUnits[] = {{"cmu", 0.0254 / 0.45}, {"cm", 0.01}, {"mm", 0.001}, {"in", 0.0254},
                {"ft", 0.3048},         {"m", 1.0},   {"u", 0.0}};
  for (const auto& unit : kUnits) {
    std::string_view name(unit.name);
    if (text.size() <= name.size() || text.substr(text.size() - name.size()) != name) continue;
    std::string_view number = text.substr(0, text.size() - name.size());
    double value = 0.0;
    auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), value);
    if (ec == std::errc() && end == number.data() + number.size() && value > 0.0 && value < 1e30) {
      return Length{value, unit.metres};
    }
    break;
  }
  return Status::InvalidArgument("compression '" + std::string(whole) + "': '" + std::string(text) +
                                 "' is not a positive length with a unit (m, cm, mm, in, ft, cmu, "
                                 "or u for the skeleton's units), e.g. 0.01cm");
}

Status ParseLossy(std::string_view lower, std::string_view whole, Layout* layout) {
  LossyOptions options;
  options.skeleton_metres_per_unit = layout->lossy.skeleton_metres_per_unit;
  std::string_view rest = lower.substr(5);  // past "lossy"
  if (!rest.empty()) {
    if (rest.front() != ':') {
      return Status::InvalidArgument("unknown compression '" + std::string(whole) + "'");
    }
    rest.remove_prefix(1);
    const size_t colon = rest.find(':');
    MOCAPDB_ASSIGN_OR_RETURN(options.error, ParseLength(rest.substr(0, colon), whole));
    if (colon != std::string_view::npos) {
      MOCAPDB_ASSIGN_OR_RETURN(options.shell, ParseLength(rest.substr(colon + 1), whole));
    }
  }
  layout->compression = Compression::kLossy;
  layout->lossy = options;
  return Status::Ok();
}

}  // namespace

Result<Layout> ParseAccessMode(std::string_view text) {
  std::string lower = Lower(text);
  std::string name = lower;
  std::string_view argument;
  size_t colon = lower.find(':');
  if (colon != std::string::npos) {
    name = lower.substr(0, colon);
    argument = std::string_view(text).substr(colon + 1);
  }
  Layout layout;
  if (name == "full" || name == "fullaccess") {
    layout.mode = AccessMode::kFullAccess;
  } else if (name == "joint" || name == "byjoint") {
    layout.mode = AccessMode::kByJoint;
  } else if (name == "frame" || name == "byframe") {
    layout.mode = AccessMode::kByFrame;
  } else if (name == "joint-frame" || name == "byjointandframe") {
    layout.mode = AccessMode::kByJointAndFrame;
  } else {
    return Status::InvalidArgument("unknown access mode '" + std::string(text) +
                                   "' (expected full, frame:P, joint or joint-frame:P)");
  }
  bool blocked = internal::FrameBlocks(layout.mode);
  if (blocked) {
    if (colon == std::string::npos) {
      return Status::InvalidArgument("access mode '" + std::string(text) +
                                     "' needs a block size, as in " + name + ":10");
    }
    MOCAPDB_ASSIGN_OR_RETURN(layout.frames_per_block, ParseBlockSize(argument, text));
  } else if (colon != std::string::npos) {
    return Status::InvalidArgument("access mode '" + std::string(text) + "' takes no block size");
  }
  return layout;
}

Status ParseCompression(std::string_view text, Layout* layout) {
  std::string lower = Lower(text);
  if (lower == "none") {
    layout->compression = Compression::kNone;
    return Status::Ok();
  }
  if (lower == "zstd") {
    layout->compression = Compression::kZstd;
    layout->zstd_level = 3;
    return Status::Ok();
  }
  if (lower.rfind("zstd:", 0) == 0) {
    int level = 0;
    std::string_view digits = std::string_view(lower).substr(5);
    auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), level);
    if (ec != std::errc() || end != digits.data() + digits.size() || level < 1 || level > 22) {
      return Status::InvalidArgument("compression '" + std::string(text) +
                                     "': the zstd level must be 1 to 22");
    }
    layout->compression = Compression::kZstd;
    layout->zstd_level = level;
    return Status::Ok();
  }
  if (lower.rfind("lossy", 0) == 0) return ParseLossy(lower, text, layout);
  return Status::InvalidArgument("unknown compression '" + std::string(text) +
                                 "' (expected none, zstd, zstd:LEVEL or lossy[:ERROR[:SHELL]])");
}

std::string LayoutName(const Layout& layout) {
  std::string name;
  switch (layout.mode) {
    case AccessMode::kFullAccess:
      name = "full";
      break;
    case AccessMode::kByFrame:
      name = "frame:" + std::to_string(layout.frames_per_block);
      break;
    case AccessMode::kByJoint:
      name = "joint";
      break;
    case AccessMode::kByJointAndFrame:
      name = "joint-frame:" + std::to_string(layout.frames_per_block);
      break;
  }
  if (layout.compression == Compression::kZstd)
    name += "+zstd:" + std::to_string(layout.zstd_level);
  if (layout.compression == Compression::kLossy) name += "+lossy";
  return name;
}

std::string PaperName(const Layout& layout) {
  switch (layout.mode) {
    case AccessMode::kFullAccess:
      return "FullAccess";
    case AccessMode::kByFrame:
      return "ByFrame:" + std::to_string(layout.frames_per_block);
    case AccessMode::kByJoint:
      return "ByJoint";
    case AccessMode::kByJointAndFrame:
      return "ByJointAndFrame:" + std::to_string(layout.frames_per_block);
  }
  return "?";
}

uint64_t FragmentCount(const Layout& layout, uint32_t frame_count, uint32_t joint_count) {
  const uint32_t block_frames =
      internal::BlockFramesFor(layout.mode, layout.frames_per_block, frame_count);
  return internal::FragmentCountFor(layout.mode, joint_count,
                                    internal::BlockCountFor(frame_count, block_frames));
}

}  // namespace mocapdb
