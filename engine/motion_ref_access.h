// MotionRefAccess: the engine's only door to the private state of a MotionRef
// and of a DatabaseSnapshot. Database::Find builds refs with Point,
// ForEachMotion with Make and SetMotion; the read paths take the snapshot,
// entry and column space back out. Internal: not
// installed.
#pragma once

#include <array>
#include <bit>
#include <cstring>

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
  // `snapshot`, holding it: what Find returns, filled in place in its Result.
  // The fields come straight from a copy of the mapped entry and are written
  // in place: a MotionAccess in between was zero-filled, then read back
  // through stores of another width, and its stalls were half of Find's own
  // time.
  static void Point(const Snapshot& snapshot, uint32_t index, MotionRef* ref) {
    ref->snapshot_ = SnapshotPin(&snapshot);
    // Copied as raw bytes: a MotionEntry declared here would be zero-filled
    // (rep stos) before the copy.
    std::array<std::byte, sizeof(file_format::MotionEntry)> raw;
    std::memcpy(raw.data(), snapshot.base() + snapshot.EntryFileOffset(index), raw.size());
    const auto entry = std::bit_cast<file_format::MotionEntry>(raw);
    SetEntry(entry, index, snapshot.base() + entry.extent_offset, ref);
  }
  // Points *ref at another motion of the snapshot it already holds, keeping
  // that hold (no atomic operation): ForEachMotion reuses one ref.
  static void SetMotion(const MotionAccess& access, MotionRef* ref) {
    SetEntry(access.entry, access.entry_index, access.extent, ref);
  }
  static const Snapshot* snapshot(const MotionRef& ref) { return SnapshotOf(ref.snapshot_); }
  static const SnapshotPin& holder(const MotionRef& ref) { return ref.snapshot_; }
  static uint32_t entry_index(const MotionRef& ref) { return ref.entry_index_; }
  static const ColumnSpace& columns(const MotionRef& ref) { return ref.columns_; }

  static DatabaseSnapshot MakeSnapshot(const Snapshot* snapshot) {
    return DatabaseSnapshot(SnapshotPin(snapshot));
  }
  static const Snapshot* snapshot(const DatabaseSnapshot& held) { return SnapshotOf(held.pin_); }

 private:
  // `entry` (checked, with index `index`) whose extent is mapped at `extent`.
  static void SetEntry(const file_format::MotionEntry& entry, uint32_t index,
                       const std::byte* extent, MotionRef* ref) {
    ref->key_ = std::string_view(reinterpret_cast<const char*>(extent + entry.key_offset),
                                 entry.key_length);
    ref->frame_count_ = entry.frame_count;
    ref->joint_count_ = entry.joint_count;
    ref->translated_count_ = entry.translated_count;
    ref->frame_time_ = entry.frame_time;
    ref->layout_ = StoredLayoutOf(entry);
    ref->skeleton_id_ = entry.skeleton_id;
    ref->entry_index_ = index;
    FillColumnSpace(entry, extent, &ref->columns_);
  }
};

}  // namespace mocapdb::internal
