// Internal to server/: matches grouped so that a run of neighbouring frames of
// one motion counts once (spec/http.md, /api/match `group`). Motion matching
// finds a good frame's neighbours too (006_10@309, @310, @311); an animator
// wants the distinct places.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mocapdb/pose_index.h"

namespace mocapdb::server::internal {

// How many matches to search for so that grouping them yields the first k
// groups exactly: each kept match suppresses at most 2 * window others.
size_t MatchesToGroup(size_t k, uint32_t window);

// Walks `matches` (ascending cost) and keeps each one farther than `window`
// frames from every match already kept of the same motion, at most k. A match
// is suppressed only by better ones, so a prefix of the full ranking of at
// least MatchesToGroup(k, window) matches gives the same answer as all of it.
std::vector<PoseMatch> GroupNeighbours(std::span<const PoseMatch> matches, uint32_t window,
                                       size_t k);

}  // namespace mocapdb::server::internal
