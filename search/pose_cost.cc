#include "mocapdb/pose_cost.h"

namespace mocapdb {

Result<CostBreakdown> ExplainCost(const PoseIndex& index, std::span<const float> query,
                                  const PoseMatch& match, const PoseSearchOptions& options) {
  if (query.size() != index.dimensions()) {
    return Status::InvalidArgument("cost: the query has " + std::to_string(query.size()) +
                                   " values, the index " + std::to_string(index.dimensions()));
  }
  MOCAPDB_ASSIGN_OR_RETURN(std::vector<float> row, index.StoredFeatures(match.key, match.frame));
  CostBreakdown breakdown;
  size_t d = 0;
  for (const FeatureSpec& feature : index.schema().features()) {
    FeatureCost part{feature.name, 0.0};
    for (uint32_t v = 0; v < ValueCount(feature.quantity); ++v, ++d) {
      const double difference = static_cast<double>(query[d]) - row[d];
      part.cost += difference * difference;
    }
    breakdown.total += part.cost;
    breakdown.features.push_back(std::move(part));
  }
  const std::vector<FeatureGroup>& groups = index.schema().groups();
  if (!groups.empty()) {
    std::vector<bool> grouped(breakdown.features.size(), false);
    for (const FeatureGroup& group : groups) {
      GroupCost part{group.name, 0.0};
      for (size_t f : group.features) {
        part.cost += breakdown.features[f].cost;
        grouped[f] = true;
      }
      breakdown.groups.push_back(std::move(part));
    }
    GroupCost rest{std::string(kUngroupedFeatures), 0.0};
    bool any_ungrouped = false;
    for (size_t f = 0; f < grouped.size(); ++f) {
      if (grouped[f]) continue;
      rest.cost += breakdown.features[f].cost;
      any_ungrouped = true;
    }
    if (any_ungrouped) breakdown.groups.push_back(std::move(rest));
  }
  if (options.current && options.current->key == match.key &&
      options.current->frame + 1 == match.frame) {
    breakdown.continuation_bias = 0.0 - static_cast<double>(options.continuation_bias);  // never -0
    breakdown.total += breakdown.continuation_bias;
  }
  return breakdown;
}

}  // namespace mocapdb
