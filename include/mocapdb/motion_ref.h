// MotionRef: the handle of a stored motion that Database::Find returns and every read
// takes (the read vocabulary of database.h: this, read_request.h and motion_view.h).
//
// ColumnSpace is an internal struct held by value in the public MotionRef: a view reads
// its column from it with no lookup and no allocation, so its size
// must be known here; only the engine (engine/motion_ref_access.h) reads or writes it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "mocapdb/database_snapshot.h"
#include "mocapdb/layout.h"

namespace mocapdb {

namespace internal {
class Snapshot;
struct MotionRefAccess;  // engine/motion_ref_access.h: the engine's door to a MotionRef

// Where one found motion's columns lie in the map, copied from its checked entry
// by Find so that a view reads only its column's 16-byte descriptor. Private to
// MotionRef: no caller can build or change one.
struct ColumnSpace {
  const std::byte* extent = nullptr;     // the column descriptors start here
  const std::byte* data = nullptr;       // the data region
  const std::byte* constants = nullptr;  // the constants region
  uint64_t data_length = 0;
  uint64_t constants_length = 0;
  uint32_t joint_count = 0;
  uint32_t block_frames = 0;
  uint32_t block_count = 0;
  uint32_t varying_count = 0;
  bool compressed = false;
};

}  // namespace internal

// A stored motion as found in the directory: a small, copyable, opaque handle
// (no allocation). Only Database::Find and ForEachMotion make valid ones; a
// default-constructed MotionRef is refused by every Database call. Holds the
// committed state it was found in (database_snapshot.h): valid, and naming
// that stored version, for as long as it is held. Copying one is an atomic
// increment; passing it by reference costs nothing.
class MotionRef {
 public:
  MotionRef() = default;

  // A description of a motion held outside any Database, for a MotionStore of
  // one's own (select/): it carries the counts and nothing else, and every
  // Database call refuses it. `key` must outlive the ref.
  static MotionRef Describe(std::string_view key, uint32_t frame_count, uint32_t joint_count,
                            uint32_t translated_count, double frame_time,
                            uint32_t skeleton_id = 0) {
    MotionRef ref;
    ref.key_ = key;
    ref.frame_count_ = frame_count;
    ref.joint_count_ = joint_count;
    ref.translated_count_ = translated_count;
    ref.frame_time_ = frame_time;
    ref.skeleton_id_ = skeleton_id;
    return ref;
  }

  std::string_view key() const { return key_; }
  uint32_t frame_count() const { return frame_count_; }
  uint32_t joint_count() const { return joint_count_; }
  uint32_t translated_count() const { return translated_count_; }  // joints with position channels
  double frame_time() const { return frame_time_; }                // seconds per frame
  const Layout& layout() const { return layout_; }
  uint32_t skeleton_id() const { return skeleton_id_; }      // equal ids: one shared skeleton
  bool valid() const { return snapshot_.get() != nullptr; }  // made by a Database

  // True when both name the same stored version of a motion (the same entry of
  // the same committed state; a state's address is not reused while held).
  bool SameEntry(const MotionRef& other) const {
    return snapshot_.get() == other.snapshot_.get() && entry_index_ == other.entry_index_;
  }

 private:
  friend struct internal::MotionRefAccess;

  std::string_view key_;
  uint32_t frame_count_ = 0;
  uint32_t joint_count_ = 0;
  uint32_t translated_count_ = 0;
  double frame_time_ = 0.0;
  Layout layout_;
  uint32_t skeleton_id_ = 0;
  uint32_t entry_index_ = 0;
  internal::SnapshotPin snapshot_;
  internal::ColumnSpace columns_;
};

}  // namespace mocapdb
