#include "mocapdb/motion_keys.h"

namespace mocapdb {

Result<KeyFrom> ParseKeyFrom(std::string_view text) {
  if (text == "auto") return KeyFrom::kAuto;
  if (text == "stem") return KeyFrom::kStem;
  if (text == "path") return KeyFrom::kPath;
  return Status::InvalidArgument("--key-from " + std::string(text) +
                                 ": expected stem, path or auto");
}

namespace {

// The path without its extension, '/'-separated, without "." parts or a root.
std::string PathKey(const std::filesystem::path& relative) {
  std::filesystem::path without_extension = relative.lexically_normal();
  without_extension.replace_extension();
  std::string key;
  for (const std::filesystem::path& part : without_extension.relative_path()) {
    const std::string text = part.generic_string();
    if (text.empty() || text == ".") continue;
    if (!key.empty()) key += '/';
    key += text;
  }
  return key;
}

}  // namespace

std::string MotionKeyFor(const std::filesystem::path& file, const std::filesystem::path& root,
                         const KeyRule& rule) {
  const bool use_path =
      rule.from == KeyFrom::kPath || (rule.from == KeyFrom::kAuto && !root.empty());
  std::string key;
  if (!use_path) {
    key = file.stem().string();
  } else if (root.empty()) {
    key = PathKey(file);
  } else {
    key = PathKey(file.lexically_relative(root));
  }
  return rule.prefix + key;
}

}  // namespace mocapdb
