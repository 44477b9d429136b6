// Internal: the errors of the query language: positions with a caret line,
// and "did you mean" for unknown names, by edit distance.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/status.h"

namespace mocapdb {

// The Levenshtein distance between a and b, counting bytes, case-insensitive
// for ASCII letters.
size_t EditDistance(std::string_view a, std::string_view b);

// The candidate nearest to `name` among count candidates (get(i)), if one is
// near enough to be a plausible typo: distance <= max(2, name.size() / 3).
std::optional<std::string> NearestName(std::string_view name, size_t count,
                                       const std::function<std::string_view(size_t)>& get);

// "; did you mean 'X'?" or "" (the name as ShownName shows it).
std::string DidYouMean(const std::optional<std::string>& suggestion);
// "; did you mean 'A', 'B' or \"C[x]\"?". REQUIRES: suggestions not empty.
std::string DidYouMeanOneOf(const std::vector<std::string>& suggestions);

// InvalidArgument "query:1:COLUMN: message" followed by the query text and a
// caret line. `position` is the 1-based byte position in `text` (0: none, then
// just the message); COLUMN counts UTF-8 characters.
Status QueryError(std::string_view text, uint32_t position, std::string_view message);

}  // namespace mocapdb
