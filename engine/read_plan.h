// The plan of one materializing read (Database::Get), made before a byte of
// motion data is read: the request checked against the motion, constant
// columns written at once, and for every other output column where it goes
// and where its chunks lie. The executor of the motion's storage kind then
// runs the plan top to bottom: uncompressed_read.h (column chunks in the map)
// or compressed_read.h (zstd fragments). Internal to engine/.
//
//   Database::Get -> CheckRead -> PlanRead -> PrepareColdRead -> ReadUncompressed
//                                                             or ReadCompressed
//
// On a failed read the caller poisons the output (PoisonOutput), so no number
// from a damaged chunk survives in it.
//
// Thread safety: reentrant; the plan lives in per-thread scratch (thread_local)
// that reads reuse, so a steady stream of reads allocates nothing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/motion_access.h"
#include "format/checksum.h"
#include "mocapdb/database.h"

namespace mocapdb::internal {

// One output column of a read: stored column `column` goes to `destination`.
struct ColumnRead {
  uint32_t column = 0;
  uint32_t element_bytes = 16;       // 16 rotation, 12 translation
  std::byte* destination = nullptr;  // element of frame request.frames.begin
  size_t destination_stride = 0;     // bytes between consecutive frames
  ColumnRef ref;                     // where the stored column lies (checked)

  // Joint-major output: the frames of a chunk land side by side.
  bool contiguous() const { return destination_stride == element_bytes; }
  // Uncompressed: the chunk of this column in block `block`.
  const std::byte* chunk(uint32_t block) const {
    return ref.base + uint64_t{block} * ref.block_stride;
  }
};

// Columns of a plan an uncompressed read moves together (uncompressed_read.cc):
// one column, or two rotation columns whose frame-major rows sit side by side.
struct ColumnLane {
  uint32_t first = 0;  // the first column's index in ReadPlan::columns()
  uint32_t width = 1;  // 1 or 2 columns
};

struct ReadPlan {
  FrameRange frames;
  bool verify = false;
  // Storage of columns(): grown to the most columns a read on this thread has
  // planned and never shrunk, so that PlanRead checks each column straight
  // into its slot and a steady stream of reads allocates nothing.
  std::vector<ColumnRead> slots;
  uint32_t column_count = 0;

  // The varying columns, in request order; constants were written by PlanRead.
  std::span<ColumnRead> columns() { return {slots.data(), column_count}; }
  std::span<const ColumnRead> columns() const { return {slots.data(), column_count}; }
  bool empty() const { return frames.size() == 0 || column_count == 0; }
};

// Stored bytes [begin, end) in the map.
struct ByteRange {
  const std::byte* begin = nullptr;
  const std::byte* end = nullptr;
};

// The per-thread state reads reuse: the motion being read, the plan, the
// lanes and checksum streams of an uncompressed read, one decompressed
// fragment, the byte ranges of a cold read (read_advice.h). The motion is
// here, not on Get's stack, because a fresh MotionAccess is zero-filled
// (rep stos) before the entry is copied over it: 5% of a small Get.
struct ReadScratch {
  MotionAccess motion;
  ReadPlan plan;
  std::vector<ByteRange> ranges;
  std::vector<ColumnLane> lanes;
  std::vector<ChecksumStream> streams;
  std::vector<std::byte> fragment;
};
ReadScratch& ThreadReadScratch();

// InvalidArgument unless the frames, joints and buffer sizes fit the motion.
Status CheckRead(const MotionAccess& motion, const GetRequest& request, const PoseBuffer& out);

// Fills *plan (verifying the header region first when the request verifies);
// constant columns and absent root positions are written into `out` now.
// REQUIRES: CheckRead passed.
Status PlanRead(const MotionAccess& motion, const GetRequest& request, const PoseBuffer& out,
                ReadPlan* plan);

// Corruption unless the header region (column table, constants, key,
// warnings) matches its checksum.
Status VerifyHeaderRegion(const MotionAccess& motion);

// Overwrites every output buffer with NaN (after a failed read).
void PoisonOutput(const PoseBuffer& out);

}  // namespace mocapdb::internal
