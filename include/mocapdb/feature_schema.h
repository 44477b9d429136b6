// FeatureSchema: which pose features motion matching compares (spec/features.md
// section 2): joint roles bound to each skeleton's joints, and an ordered list of
// features (a quantity of a role at a time offset, with a weight).
//
// A schema is a value: parse it from text (Parse), take the default (Holden's 27
// values, Default), bind it to a skeleton (Bind). Pure and thread-safe.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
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

// The rule that bound a role (spec/features.md section 2.1).
enum class BindRule : uint8_t { kExplicit, kName, kStructure };
std::string_view BindRuleName(BindRule rule);  // "explicit", "name", "structure"

// How one role is bound to a skeleton, or why it is not.
struct RoleBinding {
  std::string role;
  std::optional<uint32_t> joint;  // nullopt: no rule binds it
  BindRule rule = BindRule::kName;
  std::string detail;  // what bound it ("word 'thigh' (left)"), or everything tried
};

// A schema bound to one skeleton: a joint index per role, and how.
struct FeatureBinding {
  std::map<std::string, uint32_t, std::less<>> joints;
  std::vector<RoleBinding> roles;  // in role order
  uint32_t joint(std::string_view role) const { return joints.find(role)->second; }
};

// `joint` lines that apply to the skeletons a `skeleton` line selects
// (section 2.3): by the rig hash (RigHash), or by a motion's key.
struct SkeletonScope {
  std::optional<uint64_t> skeleton_hash;  // else by key
  std::string key;
  // With a key: the rig hash of that motion's skeleton, when resolved against
  // a database (ResolveKeyScopes), so that the scope selects every motion of
  // that rig. Not part of the text.
  std::optional<uint64_t> key_rig_hash;
  std::map<std::string, std::string, std::less<>> joints;
};

// The rig hash of spec/features.md section 2.3 (every joint's parent, offset
// and name), which `skeleton hash` scopes select by.
uint64_t RigHash(const Skeleton& skeleton);

// A named group of features (a `group` line, spec/features.md 2.6): what the
// cost is explained by besides each feature (trajectory, feet, velocity).
struct FeatureGroup {
  std::string name;
  std::vector<size_t> features;  // indices into features(), ascending
};
// The group the cost explanation puts the features of no named group in; no
// `group` line may take its name.
inline constexpr std::string_view kUngroupedFeatures = "other";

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
  // Explicit role -> joint name bindings (`joint` lines outside any scope).
  const std::map<std::string, std::string, std::less<>>& explicit_joints() const {
    return explicit_joints_;
  }
  const std::vector<SkeletonScope>& scopes() const { return scopes_; }
  // The named groups, in the order of their lines; a feature is in at most one.
  const std::vector<FeatureGroup>& groups() const { return groups_; }
  uint32_t dimensions() const;
  // "left_foot_position.x", ... one per dimension, in vector order.
  std::vector<std::string> DimensionNames() const;
  // Every role the schema needs bound: the features' and the three of the facing.
  std::vector<std::string> Roles() const;

  // The canonical text (section 2); Parse(ToText()) gives this schema back.
  std::string ToText() const;
  // H(the canonical text without its `group` lines, SEED_SECTION): groups
  // only explain costs, so naming them leaves the stored features current.
  uint64_t Hash() const;

  // This schema with each `skeleton key` scope resolved to the rig of that
  // key's motion (`rig_of` returns its rig hash, or nullopt when there is no
  // such motion: the scope then selects that key only).
  FeatureSchema WithKeyRigs(
      const std::function<std::optional<uint64_t>(std::string_view key)>& rig_of) const;

  // How each role binds to `skeleton` by the rules of section 2.1 (explicit,
  // name, structure), unbound roles included; `key` is the motion's key (for
  // `skeleton key` scopes). InvalidArgument for an explicit binding to a joint
  // the skeleton lacks.
  Result<std::vector<RoleBinding>> Explain(const Skeleton& skeleton, std::string_view key) const;
  // Binds every role, or InvalidArgument naming the first unbound role and what
  // was tried. `motion` is the motion's key (it names it in errors).
  Result<FeatureBinding> Bind(const Skeleton& skeleton, std::string_view motion) const;

 private:
  std::string TextWithoutGroups() const;

  std::vector<FeatureSpec> features_;
  std::map<std::string, std::string, std::less<>> explicit_joints_;
  std::vector<SkeletonScope> scopes_;
  std::vector<FeatureGroup> groups_;
};

}  // namespace mocapdb
