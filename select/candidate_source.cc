#include "mocapdb/candidate_source.h"

namespace mocapdb {

bool QueryCandidateSource::Next(Candidate* candidate) {
  while (cursor_.Next(&hit_)) {
    if (!hit_.start_frame && !hit_.raw_data_damaged) {
      ++hits_without_frames_;
      continue;
    }
    // A hit whose raw data is damaged is passed on (from frame 0): the
    // selector's Find of its key meets the damage and reports it.
    candidate->key = hit_.key;
    candidate->start_frame = hit_.start_frame.value_or(0);
    candidate->end_frame = hit_.end_frame;
    return true;
  }
  return false;
}

}  // namespace mocapdb
