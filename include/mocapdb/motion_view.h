// Zero-copy views of stored motion: one joint's rotations (or one translated
// joint's positions) over a frame range, read straight from the mapped file.
//
// A view is a few words of arithmetic state and a hold on its snapshot: element i lives at
//   base + (f / p) * block_stride + (f % p) * element_stride,  f = first + i
// where p is the frames per block of the motion's layout (the whole motion for
// FullAccess and ByJoint) and element_stride is 0 for a column stored once
// because it never changes. Building or reading a view allocates nothing.
//
// Lifetime: a view made by a Database holds the committed state it reads (see
// database_snapshot.h): it stays valid and unchanged for as long as it (or a
// copy) is held, across Refresh, Commit and Compact, and even after the
// Database is closed; committed bytes are never overwritten in place. Copying
// a view is one atomic increment of that state's count; moving it is free.
// Verification: views do NOT verify checksums (that would touch every byte);
// use Database::Get, which does, when the data must be proven intact.
// Views exist only for uncompressed motions (Database::Rotations returns
// NotSupported for a compressed one).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>

#include "mocapdb/database_snapshot.h"
#include "mocapdb/layout.h"
#include "mocapdb/quaternion.h"

namespace mocapdb {

template <typename T>
class ColumnView {
 public:
  ColumnView() = default;
  // `holder` keeps the memory under `base` alive (none: the caller keeps it).
  ColumnView(const std::byte* base, uint32_t first, uint32_t count, uint32_t frames_per_block,
             size_t block_stride, uint32_t element_stride, internal::SnapshotPin holder = {})
      : holder_(std::move(holder)),
        base_(base),
        first_(first),
        count_(count),
        frames_per_block_(frames_per_block),
        block_stride_(block_stride),
        element_stride_(element_stride) {}

  uint32_t size() const { return count_; }
  bool empty() const { return count_ == 0; }

  // The element for frame first + i. REQUIRES: i < size().
  const T& operator[](uint32_t i) const { return *Pointer(i); }
  const T* Pointer(uint32_t i) const {
    const FrameInBlock place = LocateFrame(first_ + i, frames_per_block_);
    return reinterpret_cast<const T*>(base_ + size_t{place.block} * block_stride_ +
                                      size_t{place.offset} * element_stride_);
  }

  // The number of elements from i on that are contiguous in memory with stride
  // element_stride() (up to the end of i's frame block or of the view).
  uint32_t ContiguousFrom(uint32_t i) const {
    const uint32_t in_block = frames_per_block_ - LocateFrame(first_ + i, frames_per_block_).offset;
    return in_block < count_ - i ? in_block : count_ - i;
  }
  // Bytes between consecutive elements inside a block: sizeof(T), or 0 for a
  // column stored once.
  uint32_t element_stride() const { return element_stride_; }
  bool constant() const { return element_stride_ == 0; }

 private:
  internal::SnapshotPin holder_;
  const std::byte* base_ = nullptr;
  uint32_t first_ = 0;
  uint32_t count_ = 0;
  uint32_t frames_per_block_ = 1;
  size_t block_stride_ = 0;
  uint32_t element_stride_ = 0;
};

using RotationView = ColumnView<Quat>;
using PositionView = ColumnView<Vec3>;

}  // namespace mocapdb
