// The transitions sidecar OUT.bvh.transitions.json that both synthesis modes
// write beside their BVH (spec/path-synthesis.md section 3), and its reader
// for `mocapdb evaluate`.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mocapdb/ground_path.h"
#include "mocapdb/motion.h"
#include "mocapdb/output_file.h"
#include "mocapdb/status.h"

namespace mocapdb::cli {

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
// InvalidArgument naming the file and what is wrong (a missing member, a
// segment that does not continue the one before, ...).
Result<TransitionsSidecar> ReadSidecar(const std::string& path);

}  // namespace mocapdb::cli
