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
  kZstd = 1,   // byte-shuffled float columns, zstd per fragment
  kLossy = 2,  // error-bounded quantization (spec/format.md 5.3): not the source's bits
};

// A length and its unit: metres_per_unit 0 means the skeleton's own units.
struct Length {
  double value = 0.0;
  double metres_per_unit = 0.0;
  bool operator==(const Length&) const = default;
};

// The bound of a lossy motion (spec/format.md 5.3.1): no virtual vertex, at
// `shell` from any joint along its axes, moves farther than `error` in any
// frame. Metric lengths are converted to the skeleton's units with
// skeleton_metres_per_unit when the writer knows it (import --unit), else by
// the rest-pose height rule of spec/interchange.md 2.3 (InvalidArgument when
// it detects no unit).
struct LossyOptions {
  Length error{0.01, 0.01};               // 0.01 cm
  Length shell{3.0, 0.01};                // 3 cm
  double skeleton_metres_per_unit = 0.0;  // 0: detect
  bool operator==(const LossyOptions&) const = default;
};

// What a lossy motion keeps of its encoding (spec/format.md 3.4.2), lengths in
// the skeleton's units.
struct LossyErrorInfo {
  double bound = 0.0;            // no virtual vertex moved farther (when !inherited)
  double shell = 0.0;            // the virtual vertices' distance from their joint
  double max_error = 0.0;        // measured over every joint and frame
  double p99_error = 0.0;        // 99th percentile of the per-joint, per-frame errors
  double metres_per_unit = 0.0;  // the skeleton's unit the bound used; NaN when unknown
  bool inherited = false;        // relaid out from a lossy motion: errors summed (an upper bound)
};

struct Layout {
  AccessMode mode = AccessMode::kFullAccess;
  uint32_t frames_per_block = 0;  // p for kByFrame and kByJointAndFrame; 0 otherwise
  Compression compression = Compression::kNone;
  int zstd_level = 3;       // used when compression == kZstd
  LossyOptions lossy = {};  // used when compression == kLossy (a stored motion's: the defaults)

  bool operator==(const Layout&) const = default;
};

// Parses "full", "frame:P", "joint", "joint-frame:P" and the paper's names
// ("FullAccess", "ByFrame:10", "ByJoint", "ByJointandFrame:10", any case).
// Leaves compression at kNone.
Result<Layout> ParseAccessMode(std::string_view text);
// Parses "none", "zstd", "zstd:LEVEL" or "lossy[:ERROR[:SHELL]]" (each a
// number and a unit: m, cm, mm, in, ft, cmu or u for the skeleton's units;
// e.g. "lossy:0.01cm:3cm") into layout->compression, zstd_level and lossy
// (its skeleton_metres_per_unit is left as it was).
Status ParseCompression(std::string_view text, Layout* layout);

// "full", "frame:10", "joint", "joint-frame:10", with "+zstd:3" or "+lossy"
// when compressed.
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
