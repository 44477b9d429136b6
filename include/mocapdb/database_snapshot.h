// DatabaseSnapshot: one committed state of a Database, held explicitly (as
// leveldb's GetSnapshot), and the counted reference every MotionRef, view and
// PhaseIndex opened from a Database keeps of the state it came from.
//
// Lifetime rule (spec/format.md 6.2): a committed state stays readable while
// anyone holds it: the Database as its current state (until the next Refresh,
// Commit or Compact moves it on), a DatabaseSnapshot, a MotionRef, a view or
// a Sampler. When the last holder goes, the state is freed, and its mapping
// is unmapped once no state uses it. Holders may outlive the Database object
// that made them (the state needs nothing from it), but every read through
// one is a Database call, so a live Database is needed to read.
//
// Cost: copying a holder is one atomic increment of a count shared by
// everything that holds that state (and dropping it one decrement); moving
// one is free. Thread safety: holders may be copied and dropped on any
// threads at once, also while another thread refreshes the Database.
#pragma once

#include <atomic>
#include <cstdint>
#include <utility>

namespace mocapdb {

class Database;

namespace internal {

struct MotionRefAccess;  // engine/motion_ref_access.h

// The count of a state's holders. Only internal::Snapshot (engine/snapshot.h)
// derives from it; it lives in this header so that copying a holder is an
// inline atomic add rather than a call.
class SnapshotHolders {
 protected:
  SnapshotHolders() = default;
  ~SnapshotHolders() = default;

 private:
  friend class SnapshotPin;
  mutable std::atomic<uint64_t> holders_{0};
};

// Frees the Snapshot whose last holder went (engine/snapshot.cc).
void DestroySnapshot(const SnapshotHolders* snapshot) noexcept;

// One counted reference to a state (or none).
class SnapshotPin {
 public:
  SnapshotPin() = default;
  // A new hold on `snapshot` (which may be null: no hold).
  explicit SnapshotPin(const SnapshotHolders* snapshot) noexcept : snapshot_(snapshot) { Hold(); }
  SnapshotPin(const SnapshotPin& other) noexcept : snapshot_(other.snapshot_) { Hold(); }
  SnapshotPin(SnapshotPin&& other) noexcept : snapshot_(std::exchange(other.snapshot_, nullptr)) {}
  SnapshotPin& operator=(const SnapshotPin& other) noexcept {
    SnapshotPin copy(other);
    std::swap(snapshot_, copy.snapshot_);
    return *this;
  }
  SnapshotPin& operator=(SnapshotPin&& other) noexcept {
    SnapshotPin taken(std::move(other));
    std::swap(snapshot_, taken.snapshot_);
    return *this;
  }
  ~SnapshotPin() { Drop(); }

  const SnapshotHolders* get() const { return snapshot_; }

 private:
  void Hold() const noexcept {
    // Relaxed: a new hold is taken from an existing one, which keeps the state alive.
    if (snapshot_ != nullptr) snapshot_->holders_.fetch_add(1, std::memory_order_relaxed);
  }
  void Drop() noexcept {
    // Acquire-release: the thread that frees the state sees every read other
    // holders made of it before they let go.
    if (snapshot_ != nullptr && snapshot_->holders_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      DestroySnapshot(snapshot_);
    }
    snapshot_ = nullptr;
  }

  const SnapshotHolders* snapshot_ = nullptr;
};

}  // namespace internal

// An explicit hold on one committed state: Database::GetSnapshot() takes it;
// Find, ForEachMotion and Section given it read that state, whatever the
// Database has refreshed or committed to since. Small and copyable (a copy is
// another hold). A default-constructed one holds nothing and every Database
// call refuses it.
class DatabaseSnapshot {
 public:
  DatabaseSnapshot() = default;

  bool valid() const { return pin_.get() != nullptr; }
  // The commit counter of the held state (0 when nothing is held).
  uint64_t generation() const;

 private:
  friend struct internal::MotionRefAccess;
  explicit DatabaseSnapshot(internal::SnapshotPin pin) : pin_(std::move(pin)) {}
  internal::SnapshotPin pin_;
};

}  // namespace mocapdb
