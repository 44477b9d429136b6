// FeatureSchema::Explain and Bind: roles to joints by the rules of
// spec/features.md section 2.1 (explicit lines, name patterns, structure).
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <vector>

#include "features/role_names.h"
#include "features/structural_legs.h"
#include "format/checksum.h"
#include "mocapdb/feature_schema.h"

namespace mocapdb {
namespace {

std::string Hex(uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

bool Selects(const SkeletonScope& scope, uint64_t skeleton_hash, std::string_view key) {
  if (scope.skeleton_hash) return *scope.skeleton_hash == skeleton_hash;
  return scope.key == key || (scope.key_rig_hash && *scope.key_rig_hash == skeleton_hash);
}

// The structural answer for the five roles it can bind, computed once per Explain.
class Structure {
 public:
  Structure(const Skeleton& skeleton) : skeleton_(skeleton) {}

  std::optional<uint32_t> Hips() { return StructuralHips(skeleton_); }

  // `hips` is the hips as bound (by any rule).
  std::optional<uint32_t> Leg(std::string_view role, uint32_t hips, std::string* failure) {
    if (!legs_ || legs_hips_ != hips) {
      legs_ = FindStructuralLegs(skeleton_, hips);
      legs_hips_ = hips;
    }
    *failure = legs_->failure;
    if (role == "left_upleg") return legs_->left_upleg;
    if (role == "right_upleg") return legs_->right_upleg;
    if (role == "left_foot") return legs_->left_foot;
    if (role == "right_foot") return legs_->right_foot;
    *failure = "the structure binds hips, uplegs and feet only";
    return std::nullopt;
  }

 private:
  const Skeleton& skeleton_;
  std::optional<StructuralLegs> legs_;
  uint32_t legs_hips_ = 0;
};

}  // namespace

uint64_t RigHash(const Skeleton& skeleton) {
  std::vector<std::byte> bytes;
  for (const Joint& joint : skeleton.joints()) {
    const float offset[3] = {joint.offset.x, joint.offset.y, joint.offset.z};
    const uint32_t name_length = static_cast<uint32_t>(joint.name.size());
    const size_t at = bytes.size();
    bytes.resize(at + 20 + joint.name.size());
    std::memcpy(bytes.data() + at, &joint.parent, 4);
    std::memcpy(bytes.data() + at + 4, offset, 12);
    std::memcpy(bytes.data() + at + 16, &name_length, 4);
    std::memcpy(bytes.data() + at + 20, joint.name.data(), joint.name.size());
  }
  return Checksum64(bytes.data(), bytes.size(), ChecksumSeed::kSection);
}

std::string_view BindRuleName(BindRule rule) {
  switch (rule) {
    case BindRule::kExplicit:
      return "explicit";
    case BindRule::kName:
      return "name";
    case BindRule::kStructure:
      return "structure";
  }
  return "?";
}

FeatureSchema FeatureSchema::WithKeyRigs(
    const std::function<std::optional<uint64_t>(std::string_view key)>& rig_of) const {
  FeatureSchema resolved = *this;
  for (SkeletonScope& scope : resolved.scopes_) {
    if (!scope.skeleton_hash) scope.key_rig_hash = rig_of(scope.key);
  }
  return resolved;
}

Result<std::vector<RoleBinding>> FeatureSchema::Explain(const Skeleton& skeleton,
                                                        std::string_view key) const {
  const uint64_t skeleton_hash = RigHash(skeleton);
  Structure structure(skeleton);
  std::vector<RoleBinding> roles;
  std::optional<uint32_t> hips;
  // hips first: the structure finds the legs below the bound hips.
  std::vector<std::string> order = Roles();
  std::stable_partition(order.begin(), order.end(),
                        [](const std::string& role) { return role == kHipsRole; });
  for (const std::string& role : order) {
    RoleBinding bound;
    bound.role = role;
    const std::string* joint_name = nullptr;
    std::string scope_name;  // empty outside any scope
    for (const SkeletonScope& scope : scopes_) {
      auto it = scope.joints.find(role);
      if (joint_name == nullptr && it != scope.joints.end() && Selects(scope, skeleton_hash, key)) {
        joint_name = &it->second;
        scope_name = scope.skeleton_hash
                         ? " (scope skeleton hash " + Hex(*scope.skeleton_hash) + ")"
                         : " (scope skeleton key " + scope.key + ")";
      }
    }
    if (auto it = explicit_joints_.find(role);
        joint_name == nullptr && it != explicit_joints_.end()) {
      joint_name = &it->second;
    }
    if (joint_name != nullptr) {
      const int32_t j = skeleton.FindJoint(*joint_name);
      if (j < 0) {
        return Status::InvalidArgument(std::string(key) + ": the schema binds role '" + role +
                                       "' to joint '" + *joint_name + "'" + scope_name +
                                       ", which this skeleton does not have");
      }
      bound.joint = static_cast<uint32_t>(j);
      bound.rule = BindRule::kExplicit;
      bound.detail = "joint line" + (scope_name.empty() ? " outside any scope" : scope_name);
    } else if (std::optional<RolePattern> pattern = PatternOf(role)) {
      NameBinding by_name = BindByName(skeleton, *pattern);
      bound.joint = by_name.joint;
      bound.detail = by_name.detail;
      if (!bound.joint) {
        std::string failure;
        if (role == kHipsRole) {
          bound.joint = structure.Hips();
          failure = "an empty skeleton";
        } else if (hips) {
          bound.joint = structure.Leg(role, *hips, &failure);
        } else {
          failure = "no hips";
        }
        if (bound.joint) {
          bound.rule = BindRule::kStructure;
          bound.detail = "bind pose (" + bound.detail + " bound nothing)";
        } else {
          bound.detail += "; structure: " + failure;
        }
      }
    } else {
      bound.detail = "the role has no name patterns";
    }
    if (role == kHipsRole) hips = bound.joint;
    roles.push_back(std::move(bound));
  }
  std::sort(roles.begin(), roles.end(),
            [](const RoleBinding& a, const RoleBinding& b) { return a.role < b.role; });
  return roles;
}

Result<FeatureBinding> FeatureSchema::Bind(const Skeleton& skeleton,
                                           std::string_view motion) const {
  MOCAPDB_ASSIGN_OR_RETURN(std::vector<RoleBinding> roles, Explain(skeleton, motion));
  FeatureBinding binding;
  for (const RoleBinding& role : roles) {
    if (!role.joint) {
      return Status::InvalidArgument(std::string(motion) + ": no joint for role '" + role.role +
                                     "' (" + role.detail + "); bind one with a line 'joint " +
                                     role.role + " NAME' in a schema file");
    }
    binding.joints.emplace(role.role, *role.joint);
  }
  binding.roles = std::move(roles);
  return binding;
}

}  // namespace mocapdb
