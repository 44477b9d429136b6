// A match's cost explained (spec/features.md section 6.2): the part of each
// feature of the schema (and of each group it names) and the bias terms,
// which sum to the reported cost.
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

// A group's part: the sum of its features' parts (in schema order).
struct GroupCost {
  std::string group;  // a `group` line's name, or kUngroupedFeatures
  double cost = 0.0;
};

struct CostBreakdown {
  std::vector<FeatureCost> features;  // in schema order
  // When the schema names groups: each group in the order of its line, then
  // kUngroupedFeatures for the features in none (if any); empty otherwise.
  // With continuation_bias they sum to `total` as the features do.
  std::vector<GroupCost> groups;
  double continuation_bias = 0.0;  // <= 0: subtracted when the match continues `current`
  // The sum of the parts: the match's cost up to float rounding (the search
  // sums in float, eight lanes; the parts in double).
  double total = 0.0;
};

// The parts of `match`'s cost for the normalised `query` the search was given,
// under the same `options` (for the bias). NotFound for a key the index lacks.
Result<CostBreakdown> ExplainCost(const PoseIndex& index, std::span<const float> query,
                                  const PoseMatch& match, const PoseSearchOptions& options);

}  // namespace mocapdb
