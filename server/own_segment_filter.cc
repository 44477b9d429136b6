#include "server/own_segment_filter.h"

#include <limits>
#include <utility>

namespace mocapdb::server::internal {

OwnSegmentFilter::OwnSegmentFilter(CandidateSource* inner, std::string key, uint32_t end,
                                   uint32_t window)
    : inner_(inner),
      key_(std::move(key)),
      first_(end > window ? end - window : 0),
      end_(end > std::numeric_limits<uint32_t>::max() - window
               ? std::numeric_limits<uint32_t>::max()
               : end + window) {}

bool OwnSegmentFilter::Next(Candidate* candidate) {
  while (inner_->Next(candidate)) {
    const uint32_t candidate_end =
        candidate->end_frame.value_or(std::numeric_limits<uint32_t>::max());
    const bool overlaps = candidate->start_frame < end_ && candidate_end > first_;
    if (candidate->key == key_ && overlaps) {
      ++skipped_;
      continue;
    }
    return true;
  }
  return false;
}

}  // namespace mocapdb::server::internal
