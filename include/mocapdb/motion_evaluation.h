// Measures of a synthesized motion (spec/evaluation.md): foot sliding under a
// stated contact rule, the pose and joint-velocity jump at each transition
// against the motion's ordinary frame-to-frame change. The path error is
// MeasurePathError (mocapdb/ground_path.h). Pure functions, thread-safe.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mocapdb/feature_schema.h"
#include "mocapdb/motion.h"
#include "mocapdb/status.h"

namespace mocapdb {

// Section 2: a foot is in contact when at most height_fraction leg lengths
// above the ground and slower than speed_fraction leg lengths per second on it.
struct ContactRule {
  double height_fraction = 0.05;
  double speed_fraction = 1.0;
};

struct FootSliding {
  std::string role;   // "left_foot" or "right_foot"
  std::string joint;  // the joint bound to it
  uint32_t contact_frames = 0;
  double mean_speed = 0.0;  // units per second, over the contact frames
  double max_speed = 0.0;
  double distance = 0.0;  // units slid
};

struct FootSlidingReport {
  double leg_length = 0.0;
  double ground = 0.0;            // the lowest foot height of the motion
  std::vector<FootSliding> feet;  // left, right
};

// `binding` binds left_foot, right_foot, left_upleg and right_upleg on
// motion.skeleton (FeatureSchema::Bind). InvalidArgument when a foot does not
// hang below its upper leg or the frame time is not positive.
Result<FootSlidingReport> MeasureFootSliding(const Motion& motion, const FeatureBinding& binding,
                                             const ContactRule& rule);

struct TransitionJump {
  uint32_t frame = 0;
  double pose_jump = 0.0;      // radians, summed over joints
  double velocity_jump = 0.0;  // radians per second, summed over joints
};

struct TransitionReport {
  std::vector<TransitionJump> transitions;  // the measurable ones, in the given order
  std::vector<uint32_t> unmeasured;         // outside [2, n - 2]
  // Medians of the same measures over the other frames (section 3); 0 when none.
  double median_pose_change = 0.0;
  double median_velocity_change = 0.0;
};

// REQUIRES: motion.frame_time > 0.
TransitionReport MeasureTransitions(const Motion& motion, std::span<const uint32_t> transitions);

}  // namespace mocapdb
