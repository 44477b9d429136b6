#include "mocapdb/feature_schema.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>

#include "format/checksum.h"

namespace mocapdb {
namespace {

struct Field {
  std::string_view text;
  size_t column = 0;  // 1-based
};

std::vector<Field> SplitFields(std::string_view line) {
  std::vector<Field> fields;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= line.size() || line[i] == '#') break;
    size_t begin = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '#') ++i;
    fields.push_back({line.substr(begin, i - begin), begin + 1});
  }
  return fields;
}

bool ValidName(std::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name) {
    bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
              c == '_' || c == '.';
    if (!ok) return false;
  }
  return true;
}

std::string FormatNumber(double value) {
  char buffer[64];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, end);
}

// A `skeleton` line (section 2.3); nullopt for `skeleton any`.
Result<std::optional<SkeletonScope>> ParseScope(const std::vector<Field>& fields) {
  constexpr char kForm[] = "expected 'skeleton hash HEX', 'skeleton key KEY' or 'skeleton any'";
  if (fields.size() == 2 && fields[1].text == "any") return std::optional<SkeletonScope>();
  if (fields.size() != 3) return Status::InvalidArgument(kForm);
  SkeletonScope scope;
  const std::string_view value = fields[2].text;
  if (fields[1].text == "key") {
    scope.key = std::string(value);
  } else if (fields[1].text == "hash") {
    uint64_t hash = 0;
    auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), hash, 16);
    const bool lower_hex = value.find_first_not_of("0123456789abcdef") == std::string_view::npos;
    if (value.size() != 16 || !lower_hex || ec != std::errc() || ptr != value.data() + 16) {
      return Status::InvalidArgument("a skeleton hash is 16 lower-case hex digits, not '" +
                                     std::string(value) + "'");
    }
    scope.skeleton_hash = hash;
  } else {
    return Status::InvalidArgument(kForm);
  }
  return std::optional<SkeletonScope>(std::move(scope));
}

// A `group` line, resolved when every feature is known.
struct GroupLine {
  size_t number = 0;
  std::vector<Field> fields;
};

// The groups of `lines` over `features` (spec/features.md 2.6).
Result<std::vector<FeatureGroup>> ResolveGroups(const std::vector<FeatureSpec>& features,
                                                const std::vector<GroupLine>& lines,
                                                std::string_view source) {
  std::vector<FeatureGroup> groups;
  std::map<std::string_view, size_t> feature_index;
  for (size_t i = 0; i < features.size(); ++i) feature_index[features[i].name] = i;
  std::vector<std::string_view> group_of(features.size());
  std::set<std::string_view> group_names;
  for (const GroupLine& line : lines) {
    auto error = [&](const Field& field, const std::string& what) {
      return Status::InvalidArgument(std::string(source) + ":" + std::to_string(line.number) + ":" +
                                     std::to_string(field.column) + ": " + what);
    };
    const Field& name = line.fields[1];
    if (!ValidName(name.text)) return error(name, "a group name is 1 to 64 of [A-Za-z0-9_.]");
    if (name.text == kUngroupedFeatures) {
      return error(name, "'other' names the features in no group; choose another name");
    }
    if (!group_names.insert(name.text).second) {
      return error(name, "group '" + std::string(name.text) + "' is defined twice");
    }
    FeatureGroup group{std::string(name.text), {}};
    for (size_t f = 2; f < line.fields.size(); ++f) {
      const Field& feature = line.fields[f];
      auto it = feature_index.find(feature.text);
      if (it == feature_index.end()) {
        return error(feature, "no feature '" + std::string(feature.text) + "'");
      }
      if (!group_of[it->second].empty()) {
        return error(feature, "feature '" + std::string(feature.text) + "' is already in group '" +
                                  std::string(group_of[it->second]) + "'");
      }
      group_of[it->second] = name.text;
      group.features.push_back(it->second);
    }
    std::sort(group.features.begin(), group.features.end());
    groups.push_back(std::move(group));
  }
  return groups;
}

}  // namespace

uint32_t ValueCount(FeatureQuantity quantity) {
  return quantity == FeatureQuantity::kPosition || quantity == FeatureQuantity::kVelocity ? 3 : 2;
}

std::string_view QuantityName(FeatureQuantity quantity) {
  switch (quantity) {
    case FeatureQuantity::kPosition:
      return "position";
    case FeatureQuantity::kVelocity:
      return "velocity";
    case FeatureQuantity::kTrajectory:
      return "trajectory";
    case FeatureQuantity::kDirection:
      return "direction";
  }
  return "?";
}

FeatureSchema FeatureSchema::Default() {
  FeatureSchema schema;
  auto add = [&](std::string name, FeatureQuantity q, std::string role, double offset) {
    schema.features_.push_back({std::move(name), q, std::move(role), offset, 1.0});
  };
  add("left_foot_position", FeatureQuantity::kPosition, "left_foot", 0);
  add("right_foot_position", FeatureQuantity::kPosition, "right_foot", 0);
  add("left_foot_velocity", FeatureQuantity::kVelocity, "left_foot", 0);
  add("right_foot_velocity", FeatureQuantity::kVelocity, "right_foot", 0);
  add("hip_velocity", FeatureQuantity::kVelocity, "hips", 0);
  const double offsets[] = {0.333333, 0.666667, 1.0};
  const char* labels[] = {"0.33", "0.67", "1.00"};
  for (int i = 0; i < 3; ++i) {
    add(std::string("trajectory_position_") + labels[i], FeatureQuantity::kTrajectory, "hips",
        offsets[i]);
  }
  for (int i = 0; i < 3; ++i) {
    add(std::string("trajectory_direction_") + labels[i], FeatureQuantity::kDirection, "",
        offsets[i]);
  }
  return schema;
}

Result<FeatureSchema> FeatureSchema::Parse(std::string_view text, std::string_view source) {
  FeatureSchema schema;
  std::set<std::string, std::less<>> names;
  uint32_t dims = 0;
  size_t line_number = 0;
  size_t pos = 0;
  bool in_scope = false;
  // Resolved once every feature is known: a group may name features defined after it.
  std::vector<GroupLine> group_lines;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++line_number;
    pos = end + 1;
    std::vector<Field> fields = SplitFields(line);
    if (fields.empty()) continue;
    auto error = [&](const Field& field, const std::string& what) {
      return Status::InvalidArgument(std::string(source) + ":" + std::to_string(line_number) + ":" +
                                     std::to_string(field.column) + ": " + what);
    };
    const Field& head = fields[0];
    if (head.text == "joint") {
      if (fields.size() != 3) return error(head, "expected 'joint ROLE JOINT_NAME'");
      if (!ValidName(fields[1].text)) return error(fields[1], "a role is 1 to 64 of [A-Za-z0-9_.]");
      auto& joints = in_scope ? schema.scopes_.back().joints : schema.explicit_joints_;
      joints.insert_or_assign(std::string(fields[1].text), std::string(fields[2].text));
      continue;
    }
    if (head.text == "skeleton") {
      Result<std::optional<SkeletonScope>> scope = ParseScope(fields);
      if (!scope.ok())
        return error(fields.size() > 1 ? fields[1] : head, std::string(scope.status().message()));
      in_scope = scope->has_value();
      if (in_scope) schema.scopes_.push_back(std::move(**scope));
      continue;
    }
    if (head.text == "group") {
      if (fields.size() < 3) return error(head, "expected 'group NAME FEATURE...'");
      group_lines.push_back({line_number, std::move(fields)});
      continue;
    }
    if (head.text != "feature") {
      return error(head, "unknown line '" + std::string(head.text) +
                             "' (expected 'joint', 'skeleton', 'feature' or 'group')");
    }
    if (fields.size() != 6) {
      return error(head, "expected 'feature NAME QUANTITY ROLE OFFSET_S WEIGHT'");
    }
    FeatureSpec spec;
    if (!ValidName(fields[1].text)) {
      return error(fields[1], "a feature name is 1 to 64 of [A-Za-z0-9_.]");
    }
    if (names.count(fields[1].text) > 0) {
      return error(fields[1], "feature '" + std::string(fields[1].text) + "' is defined twice");
    }
    spec.name = std::string(fields[1].text);
    std::string_view q = fields[2].text;
    if (q == "position") {
      spec.quantity = FeatureQuantity::kPosition;
    } else if (q == "velocity") {
      spec.quantity = FeatureQuantity::kVelocity;
    } else if (q == "trajectory") {
      spec.quantity = FeatureQuantity::kTrajectory;
    } else if (q == "direction") {
      spec.quantity = FeatureQuantity::kDirection;
    } else {
      return error(fields[2], "unknown quantity '" + std::string(q) +
                                  "' (expected position, velocity, trajectory or direction)");
    }
    if (spec.quantity == FeatureQuantity::kDirection) {
      if (fields[3].text != "-") return error(fields[3], "a direction feature takes the role '-'");
    } else {
      if (!ValidName(fields[3].text)) return error(fields[3], "a role is 1 to 64 of [A-Za-z0-9_.]");
      spec.role = std::string(fields[3].text);
    }
    for (int i : {4, 5}) {
      std::string_view number = fields[i].text;
      double value = 0;
      auto [ptr, ec] = std::from_chars(number.data(), number.data() + number.size(), value);
      if (ec != std::errc() || ptr != number.data() + number.size() || !std::isfinite(value)) {
        return error(fields[i], "expected a finite number, not '" + std::string(number) + "'");
      }
      if (i == 5 && !(value >= 0 && value <= kMaxWeight)) {
        return error(fields[i],
                     "a weight must be between 0 and 1e6, not '" + std::string(number) + "'");
      }
      (i == 4 ? spec.offset_seconds : spec.weight) = value;
    }
    if (schema.features_.size() == kMaxFeatures) {
      return error(head, "more than " + std::to_string(kMaxFeatures) + " features");
    }
    dims += ValueCount(spec.quantity);
    if (dims > kMaxDimensions) {
      return error(head, "more than " + std::to_string(kMaxDimensions) + " dimensions");
    }
    names.insert(spec.name);
    schema.features_.push_back(std::move(spec));
  }
  if (schema.features_.empty()) {
    return Status::InvalidArgument(std::string(source) + ": a schema needs at least one feature");
  }
  MOCAPDB_ASSIGN_OR_RETURN(schema.groups_, ResolveGroups(schema.features_, group_lines, source));
  return schema;
}

uint32_t FeatureSchema::dimensions() const {
  uint32_t dims = 0;
  for (const FeatureSpec& f : features_) dims += ValueCount(f.quantity);
  return dims;
}

std::vector<std::string> FeatureSchema::DimensionNames() const {
  std::vector<std::string> names;
  for (const FeatureSpec& f : features_) {
    if (ValueCount(f.quantity) == 3) {
      for (const char* axis : {".x", ".y", ".z"}) names.push_back(f.name + axis);
    } else {
      for (const char* axis : {".x", ".z"}) names.push_back(f.name + axis);
    }
  }
  return names;
}

std::vector<std::string> FeatureSchema::Roles() const {
  std::set<std::string> roles{std::string(kHipsRole), std::string(kLeftUplegRole),
                              std::string(kRightUplegRole)};
  for (const FeatureSpec& f : features_) {
    if (!f.role.empty()) roles.insert(f.role);
  }
  return {roles.begin(), roles.end()};
}

std::string FeatureSchema::TextWithoutGroups() const {
  std::string text;
  for (const auto& [role, joint] : explicit_joints_) text += "joint " + role + " " + joint + "\n";
  for (const SkeletonScope& scope : scopes_) {
    char hex[17];
    if (scope.skeleton_hash) {
      std::snprintf(hex, sizeof hex, "%016llx",
                    static_cast<unsigned long long>(*scope.skeleton_hash));
    }
    text += scope.skeleton_hash ? "skeleton hash " + std::string(hex) + "\n"
                                : "skeleton key " + scope.key + "\n";
    for (const auto& [role, joint] : scope.joints) text += "joint " + role + " " + joint + "\n";
  }
  if (!scopes_.empty()) text += "skeleton any\n";
  for (const FeatureSpec& f : features_) {
    text += "feature " + f.name + " " + std::string(QuantityName(f.quantity)) + " " +
            (f.role.empty() ? std::string("-") : f.role) + " " + FormatNumber(f.offset_seconds) +
            " " + FormatNumber(f.weight) + "\n";
  }
  return text;
}

std::string FeatureSchema::ToText() const {
  std::string text = TextWithoutGroups();
  for (const FeatureGroup& group : groups_) {
    text += "group " + group.name;
    for (size_t f : group.features) text += " " + features_[f].name;
    text += "\n";
  }
  return text;
}

uint64_t FeatureSchema::Hash() const {
  std::string text = TextWithoutGroups();
  return Checksum64(text.data(), text.size(), ChecksumSeed::kSection);
}

}  // namespace mocapdb
