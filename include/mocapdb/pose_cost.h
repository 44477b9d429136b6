// A match's cost explained (spec/features.md section 6.2): the part of each
// feature of the schema and the bias terms, which sum to the reported cost.
// What animators tune weights with (UE5's Pose Search debugger shows the same).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "mocapdb/pose_index.h"
#include "mocapdb/status.h"

namespace mocapdb {

struct FeatureCost {
  std::string feature;  // the schema's feature name
  double cost = 0.0;    // sum over its dimensions of (q'_d - x'_d(f))^2, weights included
};

struct CostBreakdown {
  std::vector<FeatureCost> features;  // in schema order
  double continuation_bias = 0.0;     // <= 0: subtracted when the match continues `current`
  // The sum of the parts: the match's cost up to float rounding (the search
  // sums in float, eight lanes; the parts in double).
  double total = 0.0;
};

// The parts of `match`'s cost for the normalised `query` the search was given,
// under the same `options` (for the bias). NotFound for a key the index lacks.
Result<CostBreakdown> ExplainCost(const PoseIndex& index, std::span<const float> query,
                                  const PoseMatch& match, const PoseSearchOptions& options);

}  // namespace mocapdb
