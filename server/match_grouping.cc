#include "server/match_grouping.h"

namespace mocapdb::server::internal {

size_t MatchesToGroup(size_t k, uint32_t window) { return k * (2 * size_t{window} + 1); }

std::vector<PoseMatch> GroupNeighbours(std::span<const PoseMatch> matches, uint32_t window,
                                       size_t k) {
  std::vector<PoseMatch> kept;
  for (const PoseMatch& match : matches) {
    if (kept.size() == k) break;
    bool near_a_better_one = false;
    for (const PoseMatch& better : kept) {
      const uint32_t apart =
          match.frame > better.frame ? match.frame - better.frame : better.frame - match.frame;
      if (better.key == match.key && apart <= window) near_a_better_one = true;
    }
    if (!near_a_better_one) kept.push_back(match);
  }
  return kept;
}

}  // namespace mocapdb::server::internal
