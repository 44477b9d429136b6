// "1 motion", "2 motions": a count with its noun in the right number.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace mocapdb::cli {

// `count` and the singular noun, or the plural one (by default singular + "s").
inline std::string Counted(uint64_t count, std::string_view singular,
                           std::string_view plural = {}) {
  std::string text = std::to_string(count) + " ";
  if (count == 1) return text.append(singular);
  return plural.empty() ? text.append(singular).append("s") : text.append(plural);
}

}  // namespace mocapdb::cli
