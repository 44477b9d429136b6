#include "features/role_names.h"

#include <cctype>

namespace mocapdb {
namespace {

struct PartWords {
  std::string_view part;
  std::vector<std::string_view> words;
};

const std::vector<PartWords>& Parts() {
  static const std::vector<PartWords> parts = {
      {"hips", {"hips", "hip", "pelvis", "root"}},
      {"foot", {"foot", "ankle"}},
      {"upleg", {"upleg", "thigh", "upperleg", "hip"}},
      {"leg", {"leg", "calf", "shin", "knee", "lowerleg"}},
      {"hand", {"hand", "wrist", "forefoot", "frontfoot"}},
      {"toe", {"toebase", "toe", "toes"}},
  };
  return parts;
}

bool IsSeparator(char c) { return c == '_' || c == '.' || c == '-' || c == ' ' || c == '\t'; }
bool IsUpper(char c) { return c >= 'A' && c <= 'Z'; }
bool IsLower(char c) { return c >= 'a' && c <= 'z'; }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// Camel-case words of one segment, lower case.
std::vector<std::string> Words(std::string_view segment) {
  std::vector<std::string> words;
  std::string word;
  for (size_t i = 0; i < segment.size(); ++i) {
    const char c = segment[i];
    const bool after_lower = i > 0 && (IsLower(segment[i - 1]) || IsDigit(segment[i - 1]));
    const bool capital_run_ends =
        i > 0 && IsUpper(segment[i - 1]) && i + 1 < segment.size() && IsLower(segment[i + 1]);
    if (IsUpper(c) && (after_lower || capital_run_ends) && !word.empty()) {
      words.push_back(std::move(word));
      word.clear();
    }
    word += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  if (!word.empty()) words.push_back(std::move(word));
  return words;
}

Side SideOf(std::string_view word) {
  if (word == "l" || word == "left") return Side::kLeft;
  if (word == "r" || word == "right") return Side::kRight;
  return Side::kNone;
}

std::string Joined(const std::vector<std::string>& words, size_t begin, size_t end) {
  std::string joined;
  for (size_t i = begin; i < end; ++i) joined += words[i];
  return joined;
}

}  // namespace

std::string_view SideName(Side side) {
  switch (side) {
    case Side::kLeft:
      return "left";
    case Side::kRight:
      return "right";
    case Side::kNone:
      break;
  }
  return "no side";
}

std::vector<JointReading> ReadJointName(std::string_view name) {
  if (size_t colon = name.rfind(':'); colon != std::string_view::npos) {
    name.remove_prefix(colon + 1);
  }
  std::vector<std::vector<std::string>> segments;
  size_t i = 0;
  while (i < name.size()) {
    while (i < name.size() && IsSeparator(name[i])) ++i;
    size_t begin = i;
    while (i < name.size() && !IsSeparator(name[i])) ++i;
    if (i > begin) segments.push_back(Words(name.substr(begin, i - begin)));
  }
  std::vector<JointReading> readings;
  for (size_t dropped = 0; dropped < segments.size(); ++dropped) {
    std::vector<std::string> words;
    for (size_t s = dropped; s < segments.size(); ++s) {
      words.insert(words.end(), segments[s].begin(), segments[s].end());
    }
    if (words.size() > 1 && SideOf(words.front()) != Side::kNone) {
      readings.push_back({SideOf(words.front()), Joined(words, 1, words.size())});
    } else if (words.size() > 1 && SideOf(words.back()) != Side::kNone) {
      readings.push_back({SideOf(words.back()), Joined(words, 0, words.size() - 1)});
    } else {
      readings.push_back({Side::kNone, Joined(words, 0, words.size())});
    }
  }
  return readings;
}

std::optional<RolePattern> PatternOf(std::string_view role) {
  RolePattern pattern;
  std::string_view part = role;
  for (auto [prefix, side] : {std::pair{std::string_view("left_"), Side::kLeft},
                              std::pair{std::string_view("right_"), Side::kRight}}) {
    if (part.substr(0, prefix.size()) == prefix) {
      pattern.side = side;
      part.remove_prefix(prefix.size());
    }
  }
  for (const PartWords& p : Parts()) {
    if (p.part == part) {
      pattern.words = p.words;
      return pattern;
    }
  }
  return std::nullopt;
}

NameBinding BindByName(const Skeleton& skeleton, const RolePattern& pattern) {
  std::vector<std::vector<JointReading>> readings;
  readings.reserve(skeleton.joint_count());
  for (const Joint& joint : skeleton.joints()) readings.push_back(ReadJointName(joint.name));
  NameBinding binding;
  std::string tried;
  for (std::string_view word : pattern.words) {
    tried += (tried.empty() ? "" : ", ") + std::string(word);
    std::optional<uint32_t> match;
    int matches = 0;
    for (size_t j = 0; j < readings.size(); ++j) {
      for (const JointReading& reading : readings[j]) {
        if (reading.side == pattern.side && reading.part == word) {
          match = static_cast<uint32_t>(j);
          ++matches;
          break;
        }
      }
    }
    if (matches == 1) {
      binding.joint = match;
      binding.detail =
          "word '" + std::string(word) + "' (" + std::string(SideName(pattern.side)) + ")";
      return binding;
    }
  }
  binding.detail = "tried names " + tried + " (" + std::string(SideName(pattern.side)) + ")";
  return binding;
}

}  // namespace mocapdb
