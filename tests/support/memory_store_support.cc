#include "tests/support/memory_store_support.h"

namespace mocapdb::testing {

void InMemoryMotionStore::Add(const std::string& key, Motion motion) {
  uint32_t id = 0;
  while (id < skeletons_.size() && !(*skeletons_[id] == *motion.skeleton)) ++id;
  if (id == skeletons_.size()) skeletons_.push_back(motion.skeleton);
  motions_[key] = Entry{std::move(motion), id};
}

Result<MotionRef> InMemoryMotionStore::Find(std::string_view key) const {
  auto it = motions_.find(key);
  if (it == motions_.end()) return Status::NotFound("no motion '" + std::string(key) + "'");
  const Motion& motion = it->second.motion;
  return MotionRef::Describe(
      it->first, motion.frame_count, static_cast<uint32_t>(motion.joint_count()),
      static_cast<uint32_t>(motion.translated_count()), motion.frame_time, it->second.skeleton_id);
}

Status InMemoryMotionStore::FillWindow(const MotionRef& motion, FrameRange frames,
                                       const FrameMetric& metric, MotionWindow* window) {
  window->Fill(motions_.at(std::string(motion.key())).motion, frames, metric);
  return Status::Ok();
}

Result<Motion> InMemoryMotionStore::Fetch(const MotionRef& motion, FrameRange frames) {
  return motions_.at(std::string(motion.key())).motion.Slice(frames);
}

bool VectorCandidateSource::Next(Candidate* candidate) {
  if (next_ == items_.size()) return false;
  const Item& item = items_[next_++];
  candidate->key = item.key;
  candidate->start_frame = item.start_frame;
  candidate->end_frame = item.end_frame;
  return true;
}

}  // namespace mocapdb::testing
