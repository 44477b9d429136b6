// Where selection's candidates come from: a stream of (motion key, start
// frame, end frame) pulled one at a time, so that a lazy query does only the
// work for the candidates actually tried (the paper's Algorithm 1 stops at the
// first good one).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "mocapdb/phase_query.h"

namespace mocapdb {

// One candidate segment: frames [start_frame, end_frame) of motion `key`.
struct Candidate {
  std::string_view key;  // valid until the next call to Next on its source
  uint32_t start_frame = 0;
  std::optional<uint32_t> end_frame;  // absent: to the end of the motion
};

class CandidateSource {
 public:
  virtual ~CandidateSource() = default;
  // Writes the next candidate and returns true, or returns false at the end
  // or on an error.
  virtual bool Next(Candidate* candidate) = 0;
  // After Next returned false: Ok at the end, else why it stopped.
  virtual Status status() const { return Status::Ok(); }
};

// The hits of a PhaseQuery, in query order, as candidates. Hits without
// frames (a key with annotations but no raw motion) are skipped and counted;
// hits whose raw data is damaged are not skipped (damage is never absence):
// the selector reports them as Corruption.
// Borrows nothing but the cursor it owns; valid while the cursor's index is.
class QueryCandidateSource : public CandidateSource {
 public:
  explicit QueryCandidateSource(QueryCursor cursor) : cursor_(std::move(cursor)) {}
  bool Next(Candidate* candidate) override;
  Status status() const override { return cursor_.status(); }
  uint64_t hits_without_frames() const { return hits_without_frames_; }

 private:
  QueryCursor cursor_;
  QueryHit hit_;
  uint64_t hits_without_frames_ = 0;
};

}  // namespace mocapdb
