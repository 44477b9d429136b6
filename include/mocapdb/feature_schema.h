// FeatureSchema: which pose features motion matching compares (spec/features.md
// section 2): joint roles bound to each skeleton's joints, and an ordered list of
// features (a quantity of a role at a time offset, with a weight).
//
// A schema is a value: parse it from text (Parse), take the default (Holden's 27
// values, Default), bind it to a skeleton (Bind). Pure and thread-safe.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/skeleton.h"
#include "mocapdb/status.h"

namespace mocapdb {

enum class FeatureQuantity : uint8_t {
  kPosition,    // x, y, z of the joint in the reference frame
  kVelocity,    // its velocity, x, y, z
  kTrajectory,  // its ground position, x, z
  kDirection,   // the character's facing, ground x, z (no role)
};

// The number of values of one feature of this quantity (3 or 2).
uint32_t ValueCount(FeatureQuantity quantity);
std::string_view QuantityName(FeatureQuantity quantity);

struct FeatureSpec {
  std::string name;
  FeatureQuantity quantity = FeatureQuantity::kPosition;
  std::string role;  // empty for kDirection
  double offset_seconds = 0.0;
  double weight = 1.0;
};

// The roles every schema binds besides its features' (the facing needs them).
inline constexpr std::string_view kHipsRole = "hips";
inline constexpr std::string_view kLeftUplegRole = "left_upleg";
inline constexpr std::string_view kRightUplegRole = "right_upleg";

// A schema bound to one skeleton: a joint index per role.
struct FeatureBinding {
  std::map<std::string, uint32_t, std::less<>> joints;
  uint32_t joint(std::string_view role) const { return joints.find(role)->second; }
};

class FeatureSchema {
 public:
  static constexpr size_t kMaxFeatures = 64;
  static constexpr size_t kMaxDimensions = 256;
  // A schema file is read only up to this size (64 features take a few KiB).
  static constexpr uint64_t kMaxTextBytes = uint64_t{1} << 20;
  // Above it a weighted value sqrt(w) x' or a cost leaves float32's range.
  static constexpr double kMaxWeight = 1e6;

  // Holden et al.'s 27 values (spec/features.md section 2.2).
  static FeatureSchema Default();
  // The text form of section 2. `source` names the text in errors
  // ("walk.schema:3:9: ...").
  static Result<FeatureSchema> Parse(std::string_view text, std::string_view source);

  const std::vector<FeatureSpec>& features() const { return features_; }
  // Explicit role -> joint name bindings (`joint` lines).
  const std::map<std::string, std::string, std::less<>>& explicit_joints() const {
    return explicit_joints_;
  }
  uint32_t dimensions() const;
  // "left_foot_position.x", ... one per dimension, in vector order.
  std::vector<std::string> DimensionNames() const;
  // Every role the schema needs bound: the features' and the three of the facing.
  std::vector<std::string> Roles() const;

  // The canonical text (section 2); Parse(ToText()) gives this schema back.
  std::string ToText() const;
  // H(ToText(), SEED_SECTION).
  uint64_t Hash() const;

  // Binds every role to a joint of `skeleton`: explicit bindings first, then
  // the name patterns of section 2.1. `motion` names the motion in errors.
  Result<FeatureBinding> Bind(const Skeleton& skeleton, std::string_view motion) const;

 private:
  std::vector<FeatureSpec> features_;
  std::map<std::string, std::string, std::less<>> explicit_joints_;
};

}  // namespace mocapdb
