// MotionRefAccess: the engine's only door to a MotionRef's private state.
// Database::Find builds refs with Make; the read paths take the snapshot,
// entry and column space back out. Internal: not installed.
#pragma once

#include "engine/motion_access.h"
#include "mocapdb/database.h"

namespace mocapdb::internal {

struct MotionRefAccess {
  static MotionRef Make(const MotionAccess& access, const Snapshot* snapshot) {
    MotionRef ref;
    ref.key_ = access.key;
    ref.frame_count_ = access.entry.frame_count;
    ref.joint_count_ = access.entry.joint_count;
    ref.translated_count_ = access.entry.translated_count;
    ref.frame_time_ = access.entry.frame_time;
    ref.layout_ = access.layout();
    ref.skeleton_id_ = access.entry.skeleton_id;
    ref.entry_index_ = access.entry_index;
    ref.snapshot_ = snapshot;
    ref.columns_ = access.space();
    return ref;
  }
  static const Snapshot* snapshot(const MotionRef& ref) { return ref.snapshot_; }
  static uint32_t entry_index(const MotionRef& ref) { return ref.entry_index_; }
  static const ColumnSpace& columns(const MotionRef& ref) { return ref.columns_; }
};

}  // namespace mocapdb::internal
