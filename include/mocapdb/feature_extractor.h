// Feature extraction: the feature vectors of every frame of a motion
// (spec/features.md section 3), by forward kinematics of the joints the schema
// needs (and their ancestors) only, in float32 with Eigen.
//
// Pure and thread-safe. Allocates the result and a position buffer of
// frames x (needed joints).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "mocapdb/feature_schema.h"
#include "mocapdb/motion.h"
#include "mocapdb/status.h"

namespace mocapdb {

// Per dimension, over the complete frames: mean and M2 (sum of squared
// deviations), Welford's update in frame order (section 4.1).
struct DimensionStats {
  double mean = 0.0;
  double m2 = 0.0;
};

// The features of one motion, as stored in its section (section 4.1).
struct MotionFeatures {
  uint32_t dimensions = 0;
  uint32_t frame_count = 0;
  double frame_time = 0.0;
  std::vector<float> values;          // frame_count * dimensions, frame-major; NaN if incomplete
  std::vector<uint8_t> flags;         // per frame: 1 complete, 0 incomplete
  std::vector<DimensionStats> stats;  // per dimension
  uint32_t complete_count = 0;
  uint32_t first_complete = 0;  // frame_count when complete_count == 0

  std::span<const float> frame(uint32_t f) const {
    return {values.data() + size_t{f} * dimensions, dimensions};
  }
};

// The features of every frame of `motion` under `schema` bound by `binding`
// (FeatureSchema::Bind on motion.skeleton). InvalidArgument when the frame
// time is not positive; `name` names the motion in errors.
Result<MotionFeatures> ExtractFeatures(const FeatureSchema& schema, const FeatureBinding& binding,
                                       const Motion& motion, std::string_view name);

// Bind, then extract.
Result<MotionFeatures> ExtractFeatures(const FeatureSchema& schema, const Motion& motion,
                                       std::string_view name);

}  // namespace mocapdb
