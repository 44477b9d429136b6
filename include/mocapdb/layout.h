// Layout: how one motion is cut into fragments (the paper's access modes) and
// whether its fragments are compressed. Chosen per motion at put time and
// changeable online with Database::Relayout.
//
//   mode              fragments for n frames, m joints   each fragment holds
//   FullAccess        1                                  every column, every frame
//   ByFrame:p         ceil(n/p)                          every column, p frames
//   ByJoint           m                                  one joint, every frame
//   ByJointAndFrame:p m * ceil(n/p)                      one joint, p frames
//
// The translations (root position and any other position channels) travel
// with joint 0's fragments in ByJoint and ByJointAndFrame, as in the paper.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "mocapdb/status.h"

namespace mocapdb {

enum class AccessMode : uint8_t {
  kFullAccess = 0,
  kByFrame = 1,
  kByJoint = 2,
  kByJointAndFrame = 3,
};

enum class Compression : uint8_t {
  kNone = 0,
  kZstd = 1,  // byte-shuffled float columns, zstd per fragment
};

struct Layout {
  AccessMode mode = AccessMode::kFullAccess;
  uint32_t frames_per_block = 0;  // p for kByFrame and kByJointAndFrame; 0 otherwise
  Compression compression = Compression::kNone;
  int zstd_level = 3;  // used when compression == kZstd

  bool operator==(const Layout&) const = default;
};

// Parses "full", "frame:P", "joint", "joint-frame:P" and the paper's names
// ("FullAccess", "ByFrame:10", "ByJoint", "ByJointandFrame:10", any case).
// Leaves compression at kNone.
Result<Layout> ParseAccessMode(std::string_view text);
// Parses "none", "zstd" or "zstd:LEVEL" into layout->compression/zstd_level.
Status ParseCompression(std::string_view text, Layout* layout);

// "full", "frame:10", "joint", "joint-frame:10", with "+zstd:3" when compressed.
std::string LayoutName(const Layout& layout);
// The paper's name: "FullAccess", "ByFrame:10", "ByJoint", "ByJointAndFrame:10".
std::string PaperName(const Layout& layout);

// Where frame `frame` lies in a motion stored in blocks of `block_frames`
// frames (P: p, or the whole motion for FullAccess and ByJoint): block f / P,
// at frame f % P of it. Views (motion_view.h) and the engine ask this one rule.
struct FrameInBlock {
  uint32_t block = 0;
  uint32_t offset = 0;
};
constexpr FrameInBlock LocateFrame(uint32_t frame, uint32_t block_frames) {
  return {frame / block_frames, frame % block_frames};
}

// The number of fragments (database entries in the paper's terms).
uint64_t FragmentCount(const Layout& layout, uint32_t frame_count, uint32_t joint_count);

}  // namespace mocapdb
