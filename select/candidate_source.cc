#include "mocapdb/candidate_source.h"

namespace mocapdb {

bool QueryCandidateSource::Next(Candidate* candidate) {
  while (cursor_.Next(&hit_)) {
    if (!hit_.start_frame) {
      ++hits_without_frames_;
      continue;
    }
    candidate->key = hit_.key;
    candidate->start_frame = *hit_.start_frame;
    candidate->end_frame = hit_.end_frame;
    return true;
  }
  return false;
}

}  // namespace mocapdb
