// FeatureSchema::Bind: roles to joints by explicit binding or by the name
// patterns of spec/features.md section 2.1.
#include <array>

#include "mocapdb/feature_schema.h"

namespace mocapdb {
namespace {

struct RolePatterns {
  std::string_view role;
  std::array<std::string_view, 7> names;  // tried in order; empty = unused
};

// Mixamo names are CMU's after the "mixamorig:" prefix, which is removed from a
// joint's name before matching (section 2.1).
constexpr RolePatterns kPatterns[] = {
    {"hips", {"Hips", "CC_Base_Hip", "Hip", "pelvis", "Pelvis", "root"}},
    {"left_foot", {"LeftFoot", "CC_Base_L_Foot", "Foot_L", "LeftAnkle", "l_foot", "lFoot"}},
    {"right_foot", {"RightFoot", "CC_Base_R_Foot", "Foot_R", "RightAnkle", "r_foot", "rFoot"}},
    {"left_upleg", {"LeftUpLeg", "CC_Base_L_Thigh", "UpperLeg_L", "LeftHip", "l_thigh", "lThigh"}},
    {"right_upleg",
     {"RightUpLeg", "CC_Base_R_Thigh", "UpperLeg_R", "RightHip", "r_thigh", "rThigh"}},
};

std::string_view Unprefixed(std::string_view name) {
  constexpr std::string_view kMixamo = "mixamorig:";
  if (name.substr(0, kMixamo.size()) == kMixamo) name.remove_prefix(kMixamo.size());
  return name;
}

}  // namespace

Result<FeatureBinding> FeatureSchema::Bind(const Skeleton& skeleton,
                                           std::string_view motion) const {
  FeatureBinding binding;
  for (const std::string& role : Roles()) {
    if (auto it = explicit_joints_.find(role); it != explicit_joints_.end()) {
      bool found = false;
      for (size_t j = 0; j < skeleton.joint_count() && !found; ++j) {
        if (skeleton.joint(j).name == it->second) {
          binding.joints.emplace(role, static_cast<uint32_t>(j));
          found = true;
        }
      }
      if (!found) {
        return Status::InvalidArgument(std::string(motion) + ": the schema binds role '" + role +
                                       "' to joint '" + it->second +
                                       "', which this skeleton does not have");
      }
      continue;
    }
    const RolePatterns* patterns = nullptr;
    for (const RolePatterns& p : kPatterns) {
      if (p.role == role) patterns = &p;
    }
    bool bound = false;
    std::string tried;
    if (patterns != nullptr) {
      for (std::string_view pattern : patterns->names) {
        if (pattern.empty() || bound) continue;
        tried += (tried.empty() ? "" : ", ") + std::string(pattern);
        int64_t match = -1;
        int matches = 0;
        for (size_t j = 0; j < skeleton.joint_count(); ++j) {
          if (Unprefixed(skeleton.joint(j).name) == pattern) {
            match = static_cast<int64_t>(j);
            ++matches;
          }
        }
        if (matches == 1) {
          binding.joints.emplace(role, static_cast<uint32_t>(match));
          bound = true;
        }
      }
    }
    if (!bound) {
      return Status::InvalidArgument(
          std::string(motion) + ": no joint for role '" + role + "' (" +
          (patterns ? "tried " + tried : std::string("the role has no name patterns")) +
          "); bind one with a line 'joint " + role + " NAME' in a schema file");
    }
  }
  return binding;
}

}  // namespace mocapdb
