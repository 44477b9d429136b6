// The transitions sidecar OUT.bvh.transitions.json that both synthesis modes
// write beside their BVH (spec/path-synthesis.md section 3), and its reader
// (tools/sidecar_reader.cc) for `mocapdb evaluate` and `mocapdb serve`.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mocapdb/ground_path.h"
#include "mocapdb/motion.h"
#include "mocapdb/output_file.h"
#include "mocapdb/status.h"

namespace mocapdb::cli {

// What a sidecar may describe (spec/path-synthesis.md section 3): segments
// (and so transitions) and path points; a sidecar beyond either is refused.
inline constexpr size_t kMaxSidecarSegments = size_t{1} << 20;
inline constexpr size_t kMaxSidecarPathPoints = size_t{1} << 22;

struct SidecarSegment {
  FrameRange output;
  std::string key;
  FrameRange source;
  std::optional<double> cost;
  std::optional<std::string> query;
};

struct TransitionsSidecar {
  std::string mode;  // "queries" or "path"
  double frame_time = 0.0;
  uint32_t frame_count = 0;
  std::vector<SidecarSegment> segments;
  std::vector<GroundPoint> path;  // "path" mode only

  // The output frame of every segment's start but the first.
  std::vector<uint32_t> Transitions() const;
};

// The sidecar's path beside a BVH: BVH + ".transitions.json".
std::string SidecarPathFor(const std::string& bvh_path);

std::string SidecarJson(const TransitionsSidecar& sidecar);
Status WriteSidecar(const TransitionsSidecar& sidecar, const std::string& path,
                    const OutputFileOptions& options);
// InvalidArgument naming the file and the place (the line and column of a
// syntax error; the member, segment or point of a wrong value): a missing
// member, a value of the wrong type or out of range, a segment that does not
// continue the one before, more segments or points than the limits. Members
// it does not know are skipped without being stored.
Result<TransitionsSidecar> ReadSidecar(const std::string& path);

}  // namespace mocapdb::cli
