// Motion matching along a ground path (spec/path-synthesis.md section 2): from
// a start frame, play stored clips and, every search interval, ask the
// PoseIndex for the frame whose features best continue the character towards
// the path (the pose part of the query from the frame playing, the trajectory
// part from the path), switching to it with inertialized rotations. The
// result is one Motion on the start motion's skeleton.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mocapdb/ground_path.h"
#include "mocapdb/motion.h"
#include "mocapdb/motion_store.h"
#include "mocapdb/pose_index.h"
#include "mocapdb/status.h"

namespace mocapdb {

// Without PathSynthesisOptions::max_frames, a path whose default length
// (2 L / speed / frame time + 1 s of frames) passes this many frames is refused:
// a path of 10^8 units at a walking speed would otherwise fill memory. 500,000
// frames are 69 minutes at 120 fps, about 440 MB of BVH text for 31 joints.
inline constexpr uint32_t kDefaultMaxPathFrames = 500'000;

struct PathSynthesisOptions {
  double search_interval_seconds = 0.1;  // N = max(1, round(this / frame time))
  double blend_halflife_seconds = 0.1;   // the inertialization's half-life
  // Target ground speed in the motions' units per second; absent: the start
  // motion's mean ground speed.
  std::optional<double> speed;
  // Only frames inside these segments (a PhaseQuery's hits, evaluated once).
  std::optional<std::vector<PoseSegment>> segments;
  float continuation_bias = 0.0f;  // PoseSearchOptions::continuation_bias
  // The most output frames; 0: 2 L / speed / frame time + 1 s of frames, at
  // most kDefaultMaxPathFrames.
  uint32_t max_frames = 0;

  // InvalidArgument unless the search interval is in (0, 60] s, the blend
  // half-life in [0.001, 60] s (shorter, the spring's rate is not finite), the
  // speed (if given) finite and positive, and the bias as CheckContinuationBias.
  Status Validate() const;
};

// Consecutive output frames played from one clip.
struct PathSegment {
  std::string key;
  FrameRange source;
  FrameRange output;
  std::optional<float> cost;  // the match that started it; none for the start
};

struct PathSynthesisResult {
  Motion motion;
  std::vector<PathSegment> segments;
  uint64_t searches = 0;
  uint64_t switches = 0;
  double search_us = 0.0;    // time spent in PoseIndex::Search, all searches
  bool reached_end = false;  // false: stopped at max_frames
  PathError path_error;
};

// REQUIRES: `index` and `store` hold the same motions (the index built from
// the store's database, or both from the same generated data).
// InvalidArgument for a start frame that is incomplete, a bad option or a
// start motion that does not move without options.speed; NotFound for an
// unknown key or a search with no candidate of the start's skeleton.
Result<PathSynthesisResult> SynthesizePath(const PoseIndex& index, MotionStore* store,
                                           const PoseLocation& start, const GroundPath& path,
                                           const PathSynthesisOptions& options);

}  // namespace mocapdb
