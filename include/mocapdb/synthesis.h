// The motion synthesis loop of the paper's Figure 1: from a start motion,
// chain one chunk per query, each chosen by selection (select/selector.h)
// against the end of what has been synthesised so far, and spliced on with
// synthesis/continuation.h (heading and root position carried on, rotations
// crossfaded). The result is one Motion on the start motion's skeleton.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/candidate_source.h"
#include "mocapdb/motion.h"
#include "mocapdb/motion_store.h"
#include "mocapdb/selector.h"
#include "mocapdb/status.h"

namespace mocapdb {

struct SynthesisOptions {
  SelectOptions select;           // how each step selects (window, threshold, mode, ...)
  uint32_t crossfade_frames = 8;  // frames of each chunk that blend the join
  // When a step's selection chooses nothing (first mode, nothing under the
  // threshold), run it again in best mode and take the nearest candidate.
  bool fall_back_to_best = true;
};

struct SynthesisStep {
  Choice choice;  // without its frames (they are in the output)
  uint64_t iterations = 0;
  SelectionTimes times;
  bool fell_back = false;  // chosen by the best-mode retry
  FrameRange output;       // the frames of the result that came from this step
};

struct SynthesisResult {
  Motion motion;
  std::vector<SynthesisStep> steps;
};

// The candidates of step `step`, a fresh pass each call (the fallback calls it
// again for the same step).
using CandidateSourceFactory = std::function<Result<std::unique_ptr<CandidateSource>>(size_t step)>;

// Runs `steps` steps from the whole of motion `start_key`, comparing every
// joint. NotFound when a step has no usable candidate at all.
Result<SynthesisResult> Synthesize(MotionStore* store, std::string_view start_key, size_t steps,
                                   const CandidateSourceFactory& sources,
                                   const SynthesisOptions& options);

}  // namespace mocapdb
