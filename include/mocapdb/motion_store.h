// MotionStore: how selection reads motion. The database implementation reads
// candidate windows through the zero-copy views a user gets
// (Database::Rotations), and falls back to Database::Get into a reusable buffer
// for compressed motions, whose bytes cannot be viewed in place. Tests provide
// an in-memory store.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "mocapdb/database.h"
#include "mocapdb/frame_distance.h"
#include "mocapdb/motion.h"
#include "mocapdb/motion_window.h"
#include "mocapdb/status.h"

namespace mocapdb {

class MotionStore {
 public:
  virtual ~MotionStore() = default;
  // The motion stored under `key`; NotFound if none. The ref's key and
  // skeleton_id are what selection compares.
  virtual Result<MotionRef> Find(std::string_view key) const = 0;
  // Frames `frames` of the metric's joints into `window`.
  // REQUIRES: frames.end <= motion.frame_count.
  virtual Status FillWindow(const MotionRef& motion, FrameRange frames, const FrameMetric& metric,
                            MotionWindow* window) = 0;
  // Frames `frames` of every joint, root positions and translations, verified.
  virtual Result<Motion> Fetch(const MotionRef& motion, FrameRange frames) = 0;
};

// A MotionStore over a Database. Borrows `db`, which must outlive it. Not
// thread-safe (the fallback buffer and the view cache are reused); one per
// thread.
//
// The views of a motion's columns are taken once, over all its frames, and
// kept (for up to kCachedMotions motions) so that a candidate window costs a
// lookup and the reads, not one Database::Rotations call per joint. A cached
// entry holds the committed state its views read (database_snapshot.h) and is
// used only for a MotionRef of the same entry of the same state (SameEntry),
// so after a Refresh() the views are taken again; the cache holds at most
// kCachedMotions motions' states until it is cleared.
class DatabaseMotionStore : public MotionStore {
 public:
  explicit DatabaseMotionStore(const Database& db) : db_(db) {}
  Result<MotionRef> Find(std::string_view key) const override;
  Status FillWindow(const MotionRef& motion, FrameRange frames, const FrameMetric& metric,
                    MotionWindow* window) override;
  Result<Motion> Fetch(const MotionRef& motion, FrameRange frames) override;

  // Windows read through views and through Get since construction.
  uint64_t viewed_windows() const { return viewed_windows_; }
  uint64_t copied_windows() const { return copied_windows_; }

 private:
  static constexpr size_t kCachedMotions = 4096;
  struct Columns {
    MotionRef motion;  // the stored version the views were taken from
    std::vector<uint32_t> joints;
    std::vector<RotationView> views;
  };
  Result<const Columns*> ColumnsOf(const MotionRef& motion, const FrameMetric& metric);

  const Database& db_;
  std::unordered_map<std::string, Columns> columns_;
  std::vector<Quat> buffer_;
  uint64_t viewed_windows_ = 0;
  uint64_t copied_windows_ = 0;
};

}  // namespace mocapdb
