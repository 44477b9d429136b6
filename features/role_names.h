// Role name patterns (spec/features.md section 2.1.1): how a joint name is read
// as an optional side and a part ("CC_Base_L_Thigh": left "thigh"), and which
// words each role's part accepts.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/skeleton.h"

namespace mocapdb {

enum class Side : uint8_t { kNone, kLeft, kRight };

// One reading of a joint name: a side and the part's words joined, lower case.
struct JointReading {
  Side side = Side::kNone;
  std::string part;
};

// Every reading of `name`, one per number of leading segments dropped.
std::vector<JointReading> ReadJointName(std::string_view name);

// A role's side and the part words it accepts, in the order they are tried;
// nullopt for a role whose part has no patterns.
struct RolePattern {
  Side side = Side::kNone;
  std::vector<std::string_view> words;
};
std::optional<RolePattern> PatternOf(std::string_view role);

// The outcome of binding a role by its name pattern.
struct NameBinding {
  std::optional<uint32_t> joint;
  std::string detail;  // the word that bound it, or the words tried
};
NameBinding BindByName(const Skeleton& skeleton, const RolePattern& pattern);

std::string_view SideName(Side side);  // "left", "right", "no side"

}  // namespace mocapdb
