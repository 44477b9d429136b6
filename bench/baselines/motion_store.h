// MotionStore: what every benchmark drives, one implementation per engine:
// mocapdb's Database, the baselines (the paper's fragments in a key-value
// store) and the memcpy floor. Get has the contract of Database::Find followed
// by Database::Get: it fills the same caller-owned PoseBuffer layout
// (frame-major rotations of the requested joints, root positions per frame).
//
// Single-threaded: one benchmark thread drives a store.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "bench/baselines/fragment_store.h"
#include "mocapdb/database.h"
#include "mocapdb/layout.h"
#include "mocapdb/motion.h"
#include "mocapdb/status.h"

namespace mocapdb::bench {

class MotionStore {
 public:
  virtual ~MotionStore() = default;

  // Stores `motion` under `key` cut into fragments as `layout` says.
  virtual Status Put(std::string_view key, const Motion& motion, const Layout& layout) = 0;
  // Makes every Put durable and readable.
  virtual Status Commit() = 0;
  // Closes and reopens read-only: the engine's own caches start empty.
  virtual Status Reopen() = 0;

  // Looks `key` up and materializes `request` into `out`.
  // REQUIRES: request.order == PoseOrder::kFrameMajor; out.translations empty
  // (the paper's fragments hold the root position only).
  virtual Status Get(std::string_view key, const GetRequest& request, const PoseBuffer& out) = 0;

  virtual std::vector<std::string> Files() const = 0;
  virtual StoreSettings Settings() const = 0;
};

// Checks the shape of a request against a motion of frame_count x joint_count
// and the buffer sizes; returns the number of joints requested.
Result<uint32_t> CheckRequest(const GetRequest& request, const PoseBuffer& out,
                              uint32_t frame_count, uint32_t joint_count);

}  // namespace mocapdb::bench
