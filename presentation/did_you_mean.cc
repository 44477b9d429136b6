#include "presentation/did_you_mean.h"

#include <algorithm>
#include <numeric>

namespace mocapdb::cli {

size_t EditDistance(std::string_view a, std::string_view b) {
  // Three rows of the dynamic programme: the swap looks two rows back.
  std::vector<size_t> before(b.size() + 1), previous(b.size() + 1), current(b.size() + 1);
  std::iota(previous.begin(), previous.end(), size_t{0});
  for (size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t substitution = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        current[j] = std::min(current[j], before[j - 2] + 1);
      }
    }
    std::swap(before, previous);
    std::swap(previous, current);
  }
  return previous[b.size()];
}

std::optional<std::string> NearestName(std::string_view given,
                                       const std::vector<std::string>& known) {
  constexpr size_t kMaxEdits = 2;
  std::optional<std::string> nearest;
  size_t nearest_distance = kMaxEdits + 1;
  for (const std::string& name : known) {
    if (name == given) continue;
    const size_t distance = EditDistance(given, name);
    if (distance < nearest_distance && 2 * distance < given.size()) {
      nearest = name;
      nearest_distance = distance;
    }
  }
  return nearest;
}

std::string DidYouMean(std::string_view given, const std::vector<std::string>& known,
                       std::string_view quote_prefix) {
  std::optional<std::string> nearest = NearestName(given, known);
  if (!nearest) return "";
  return " (did you mean '" + std::string(quote_prefix) + *nearest + "'?)";
}

Result<MotionRef> FindMotion(const Database& db, std::string_view key) {
  Result<MotionRef> found = db.Find(key);
  if (found.ok() || !found.status().IsNotFound()) return found;
  return Status::NotFound(std::string(found.status().message()) + DidYouMean(key, db.Keys()));
}

}  // namespace mocapdb::cli
