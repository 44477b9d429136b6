// MotionRefAccess: the engine's only door to the private state of a MotionRef
// and of a DatabaseSnapshot. Database::Find builds refs with Make; the read
// paths take the snapshot, entry and column space back out. Internal: not
// installed.
#pragma once

#include "engine/motion_access.h"
#include "engine/snapshot.h"
#include "mocapdb/database.h"

namespace mocapdb::internal {

struct MotionRefAccess {
  // A ref to `access` holding `snapshot` (one atomic increment).
  static MotionRef Make(const MotionAccess& access, const Snapshot* snapshot) {
    MotionRef ref;
    ref.snapshot_ = SnapshotPin(snapshot);
    SetMotion(access, &ref);
    return ref;
  }
  // Makes *ref (a default MotionRef) a ref to known-good entry `index` of
  // `snapshot`, holding it: what Find returns, filled in place in its Result
  // (a ref built on the stack and moved into the Result stalled on the move's
  // loads).
  static void Point(const Snapshot& snapshot, uint32_t index, MotionRef* ref) {
    ref->snapshot_ = SnapshotPin(&snapshot);
    MotionAccess access;
    snapshot.ResolveMappedEntry(index, &access);
    SetMotion(access, ref);
  }
  // Points *ref at another motion of the snapshot it already holds, keeping
  // that hold (no atomic operation): ForEachMotion reuses one ref.
  static void SetMotion(const MotionAccess& access, MotionRef* ref) {
    ref->key_ = access.key;
    ref->frame_count_ = access.entry.frame_count;
    ref->joint_count_ = access.entry.joint_count;
    ref->translated_count_ = access.entry.translated_count;
    ref->frame_time_ = access.entry.frame_time;
    ref->layout_ = access.layout();
    ref->skeleton_id_ = access.entry.skeleton_id;
    ref->entry_index_ = access.entry_index;
    ref->columns_ = access.space();
  }
  static const Snapshot* snapshot(const MotionRef& ref) { return SnapshotOf(ref.snapshot_); }
  static const SnapshotPin& holder(const MotionRef& ref) { return ref.snapshot_; }
  static uint32_t entry_index(const MotionRef& ref) { return ref.entry_index_; }
  static const ColumnSpace& columns(const MotionRef& ref) { return ref.columns_; }

  static DatabaseSnapshot MakeSnapshot(const Snapshot* snapshot) {
    return DatabaseSnapshot(SnapshotPin(snapshot));
  }
  static const Snapshot* snapshot(const DatabaseSnapshot& held) { return SnapshotOf(held.pin_); }
};

}  // namespace mocapdb::internal
