// "did you mean" for a mistyped name: the known name nearest by edit distance,
// offered when it is near enough to be the intended one (spec/cli.md, "Usage errors").
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/database.h"

namespace mocapdb::cli {

// The optimal string alignment distance (insertions, deletions, substitutions
// and swaps of two neighbours each count 1).
size_t EditDistance(std::string_view a, std::string_view b);

// The known name nearest to `given`, if it is at most 2 edits away and fewer
// edits than half of `given` (so that "x" does not suggest "y"); the first in
// `known`'s order on a tie.
std::optional<std::string> NearestName(std::string_view given,
                                       const std::vector<std::string>& known);

// " (did you mean 'NAME'?)" for the nearest name, or "" when none is near.
std::string DidYouMean(std::string_view given, const std::vector<std::string>& known,
                       std::string_view quote_prefix = "");

// Database::Find, whose NotFound names the nearest stored key.
Result<MotionRef> FindMotion(const Database& db, std::string_view key);

}  // namespace mocapdb::cli
