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
  if (options.current && options.current->key == match.key &&
      options.current->frame + 1 == match.frame) {
    breakdown.continuation_bias = 0.0 - static_cast<double>(options.continuation_bias);  // never -0
    breakdown.total += breakdown.continuation_bias;
  }
  return breakdown;
}

}  // namespace mocapdb
