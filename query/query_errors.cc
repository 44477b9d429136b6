#include "query/query_errors.h"

#include <algorithm>
#include <string>
#include <vector>

#include "mocapdb/phase_query.h"

namespace mocapdb {
namespace {

char Fold(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

}  // namespace

size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t substitute = diagonal + (Fold(a[i - 1]) == Fold(b[j - 1]) ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitute});
    }
  }
  return row[b.size()];
}

std::optional<std::string> NearestName(std::string_view name, size_t count,
                                       const std::function<std::string_view(size_t)>& get) {
  // Names far longer than any plausible typo are not worth a quadratic scan.
  constexpr size_t kMaxCompared = 256;
  if (name.size() > kMaxCompared) return std::nullopt;
  const size_t limit = std::max<size_t>(2, name.size() / 3);
  std::optional<std::string> best;
  size_t best_distance = limit + 1;
  for (size_t i = 0; i < count; ++i) {
    const std::string_view candidate = get(i);
    if (candidate.size() > name.size() + limit || candidate.size() + limit < name.size()) continue;
    const size_t distance = EditDistance(name, candidate);
    if (distance < best_distance) {
      best_distance = distance;
      best = std::string(candidate);
    }
  }
  return best;
}

std::string DidYouMean(const std::optional<std::string>& suggestion) {
  if (!suggestion) return "";
  return "; did you mean " + ShownName(*suggestion) + "?";
}

std::string DidYouMeanOneOf(const std::vector<std::string>& suggestions) {
  std::string text = "; did you mean ";
  for (size_t i = 0; i < suggestions.size(); ++i) {
    if (i > 0) text += i + 1 == suggestions.size() ? " or " : ", ";
    text += ShownName(suggestions[i]);
  }
  return text + "?";
}

Status QueryError(std::string_view text, uint32_t position, std::string_view message) {
  if (position == 0 || text.empty()) return Status::InvalidArgument(message);
  std::string caret;
  uint32_t column = 1;
  for (size_t i = 0; i + 1 < position && i < text.size(); ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if ((byte & 0xC0) == 0x80) continue;  // a UTF-8 continuation byte takes no column
    caret += text[i] == '\t' ? '\t' : ' ';
    ++column;
  }
  return Status::InvalidArgument("query:1:" + std::to_string(column) + ": " + std::string(message) +
                                 "\n  " + std::string(text) + "\n  " + caret + "^");
}

}  // namespace mocapdb
