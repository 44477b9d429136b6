// In-memory stand-ins for the database and the query, so that selection and
// synthesis can be tested on generated motion without either.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mocapdb/candidate_source.h"
#include "mocapdb/motion_store.h"

namespace mocapdb::testing {

// Motions by key. Skeletons get one id per distinct (structurally equal) skeleton.
class InMemoryMotionStore : public MotionStore {
 public:
  void Add(const std::string& key, Motion motion);
  Result<MotionRef> Find(std::string_view key) const override;
  Status FillWindow(const MotionRef& motion, FrameRange frames, const FrameMetric& metric,
                    MotionWindow* window) override;
  Result<Motion> Fetch(const MotionRef& motion, FrameRange frames) override;
  const Motion& motion(const std::string& key) const { return motions_.at(key).motion; }

 private:
  struct Entry {
    Motion motion;
    uint32_t skeleton_id;
  };
  std::map<std::string, Entry, std::less<>> motions_;
  std::vector<std::shared_ptr<const Skeleton>> skeletons_;
};

// A fixed list of candidates, in order.
class VectorCandidateSource : public CandidateSource {
 public:
  struct Item {
    std::string key;
    uint32_t start_frame;
    std::optional<uint32_t> end_frame;
  };
  explicit VectorCandidateSource(std::vector<Item> items) : items_(std::move(items)) {}
  bool Next(Candidate* candidate) override;
  size_t pulled() const { return next_; }

 private:
  std::vector<Item> items_;
  size_t next_ = 0;
};

}  // namespace mocapdb::testing
