// Internal to server/: the candidates of /api/select without the current
// motion's own segment. Selecting after KEY@F, a hit of KEY that overlaps the
// frames compared (the `window` frames before F) or the `window` frames after
// them is the motion continuing itself, never an answer worth showing, so it
// is skipped unless the request asks for it (spec/http.md, `include_own`).
#pragma once

#include <cstdint>
#include <string>

#include "mocapdb/candidate_source.h"

namespace mocapdb::server::internal {

class OwnSegmentFilter : public CandidateSource {
 public:
  // Skips candidates of `key` overlapping [end - window, end + window).
  // REQUIRES: inner outlives the filter.
  OwnSegmentFilter(CandidateSource* inner, std::string key, uint32_t end, uint32_t window);
  bool Next(Candidate* candidate) override;
  Status status() const override { return inner_->status(); }
  uint64_t skipped() const { return skipped_; }

 private:
  CandidateSource* inner_;
  std::string key_;
  uint32_t first_;  // [first_, end_) is left out
  uint32_t end_;
  uint64_t skipped_ = 0;
};

}  // namespace mocapdb::server::internal
