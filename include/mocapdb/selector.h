// Selector: the paper's Algorithm 1 and its extensions. Given the end of the
// current motion and a stream of candidate segments (a lazy PhaseQuery), pick
// the candidate that continues it best by DTW over the quaternions:
//
//   first  (the paper) the first candidate, in query order, whose distance is
//          < threshold; candidates are pulled one at a time, so the query does
//          only the work for the candidates tried;
//   best   the true minimum over all candidates (ties: the first in order);
//   k-best the k nearest, nearest first (ties: earlier first).
//
// Every mode abandons a candidate's DTW as soon as it provably cannot be
// chosen (against the threshold for first, the best or k-th best so far for
// the others), which never changes the answer. A time budget stops the loop
// after T microseconds with the best found so far. The report splits the time
// like the paper's Figure 5: query (pulling candidates), DTW (reading the
// candidate windows and comparing), get (fetching the chosen frames from the
// raw database).
//
// Distances are between the last `window` frames before the current motion's
// end and the first `window` frames of a candidate from its start frame (fewer
// when either motion is shorter); see select/dtw.h. Candidates are compared
// only with motions of the same skeleton; others are skipped and counted, as
// are keys without raw data. Damage found while reading (Corruption) is an
// error, never a silently skipped candidate.
//
// A Selector borrows its MotionStore, reuses its buffers across calls and is
// not thread-safe; use one per thread.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/candidate_source.h"
#include "mocapdb/dtw.h"
#include "mocapdb/frame_distance.h"
#include "mocapdb/motion.h"
#include "mocapdb/motion_store.h"
#include "mocapdb/motion_window.h"
#include "mocapdb/status.h"

namespace mocapdb {

enum class SelectMode : uint8_t { kFirst, kBest, kKBest };

struct SelectOptions {
  SelectMode mode = SelectMode::kFirst;
  uint32_t k = 1;  // kKBest: how many to return
  // kFirst accepts the first distance < threshold; every mode reports whether
  // each choice is under it.
  double threshold = std::numeric_limits<double>::infinity();
  // N, frames compared on each side; at most kMaxWindow (a DTW is O(N^2) in
  // time and memory per candidate).
  static constexpr uint32_t kMaxWindow = 1000;
  uint32_t window = 10;
  DtwOptions dtw;
  std::optional<uint64_t> budget_us;  // stop after this many microseconds
  bool fetch_frames = true;           // get the chosen frames (timed as "get")

  // InvalidArgument for a window of 0 or beyond kMaxWindow, k 0 in kKBest, or a
  // NaN or negative threshold.
  Status Validate() const;
};

// The mode of every front end (`mocapdb select` and `synthesize`, the HTTP API,
// Python) when none is asked for: first, the paper's rule, when there is a
// threshold to be under; best otherwise, since "first" without a threshold is
// the query's first hit whatever its distance. SelectOptions' own default stays
// first, the paper's Algorithm 1.
SelectMode DefaultSelectMode(double threshold);

// Parses "first", "best" or "k=K" (K >= 1) into options->mode and options->k.
Status ParseSelectMode(std::string_view text, SelectOptions* options);

struct Choice {
  std::string key;
  uint32_t start_frame = 0;
  uint32_t end_frame = 0;  // exclusive
  double distance = 0.0;
  bool under_threshold = false;
  uint64_t iteration = 0;  // its 1-based position among the candidates tried
  Motion frames;           // [start_frame, end_frame), when fetched
};

struct SelectionTimes {
  double query_us = 0.0;
  double dtw_us = 0.0;
  double get_us = 0.0;
};

struct SelectionReport {
  // first and best: at most one; k-best: up to k, nearest first. Empty when no
  // candidate qualified (first: none under the threshold before the end or the
  // budget, unless some was fully compared, then the nearest of those).
  std::vector<Choice> choices;
  uint64_t iterations = 0;              // candidates compared (the paper's "iterations")
  uint64_t abandoned = 0;               // of those, stopped early by a bound
  uint64_t skipped = 0;                 // not comparable: the sum of the three reasons below
  uint64_t skipped_no_motion = 0;       // the hit's key has no raw data (annotated only)
  uint64_t skipped_other_skeleton = 0;  // not the current motion's skeleton
  uint64_t skipped_no_frames = 0;       // the hit starts at or past its motion's end
  bool budget_exhausted = false;
  SelectionTimes times;
};

class Selector {
 public:
  // REQUIRES: store outlives the Selector.
  static Result<Selector> Create(MotionStore* store, const SelectOptions& options);

  // The current motion is stored: compares the `window` frames before
  // end_frame (its end when nullopt) over `metric`. Their checksums are
  // verified (MotionStore::Fetch): damage is Corruption, never a distance.
  Status SetCurrent(const MotionRef& motion, std::optional<uint32_t> end_frame, FrameMetric metric);
  // The current motion is in memory (the synthesis loop's output) and has the
  // skeleton the store calls skeleton_id; compares its last `window` frames.
  Status SetCurrent(const Motion& motion, uint32_t skeleton_id, FrameMetric metric);

  // Runs the selection over `source`. REQUIRES: SetCurrent succeeded.
  Result<SelectionReport> Select(CandidateSource* source);

  const SelectOptions& options() const { return options_; }

 private:
  Selector(MotionStore* store, const SelectOptions& options) : store_(store), options_(options) {}

  MotionStore* store_;
  SelectOptions options_;
  FrameMetric metric_;
  uint32_t skeleton_id_ = 0;
  uint32_t joint_count_ = 0;
  bool has_current_ = false;
  MotionWindow current_;
  MotionWindow candidate_;
  DtwComputer dtw_;
};

}  // namespace mocapdb
