// MemcpyStore: the floor every engine is measured against. It keeps each
// motion in memory already in the PoseBuffer layout and a get is one memcpy of
// the bytes the request returns (rotations, then root positions), from the
// first requested frame on.
//
// For a request of all joints that is exactly the answer. A subset of joints
// is copied from a joint-major image, one memcpy per joint of exactly that
// joint's frames (the same bytes from where they would lie if stored
// contiguously; the output is joint-major, a floor, not an engine). Reopen()
// and Files() are no-ops: there is nothing on disk.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "bench/baselines/motion_store.h"

namespace mocapdb::bench {

class MemcpyStore : public MotionStore {
 public:
  Status Put(std::string_view key, const Motion& motion, const Layout& layout) override;
  Status Commit() override { return Status::Ok(); }
  Status Reopen() override { return Status::Ok(); }
  Status Get(std::string_view key, const GetRequest& request, const PoseBuffer& out) override;
  std::vector<std::string> Files() const override { return {}; }
  StoreSettings Settings() const override;

 private:
  struct Image {
    uint32_t frame_count = 0;
    uint32_t joint_count = 0;
    std::vector<Quat> rotations;              // frame-major
    std::vector<Quat> joint_major_rotations;  // rotations[j * frame_count + f]
    std::vector<Vec3> root_positions;
  };
  // Transparent, so a lookup by string_view builds no string.
  struct KeyHash {
    using is_transparent = void;
    size_t operator()(std::string_view key) const { return std::hash<std::string_view>{}(key); }
  };
  std::unordered_map<std::string, Image, KeyHash, std::equal_to<>> images_;
};

}  // namespace mocapdb::bench
