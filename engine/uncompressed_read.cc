#include "engine/uncompressed_read.h"

#include <algorithm>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "engine/row_scatter.h"

namespace mocapdb::internal {
namespace {

// Frames per tile of the frame-major loops: a multiple of 16 frames keeps
// every tile a whole number of 64-byte checksum stripes for Quats (16 B) and
// Vec3s (12 B), so the streams advance in place; 256 frames (4 KiB per
// column) measured best for 38 joints: smaller tiles pay the per-call cost of
// the streams, larger ones spill the output rows from L2.
constexpr uint32_t kTileFrames = 256;

// The frames [lo, hi) of a block that one step reads (and hashes, when
// verifying); only the asked ones among them reach the output.
struct FrameWindow {
  uint32_t lo = 0;
  uint32_t hi = 0;
  uint32_t asked_lo = 0;
  uint32_t asked_hi = 0;
  uint32_t copy_lo() const { return std::max(lo, asked_lo); }
  uint32_t copy_hi() const { return std::min(hi, asked_hi); }
  bool all_asked() const { return asked_lo <= lo && hi <= asked_hi; }
};

// One column of the plan, or two rotation columns whose frame-major rows sit
// side by side (moved together, row_scatter.h), in one block: its chunks,
// where the block's frame 0 lands (before the buffer when the read starts
// inside the block: only asked frames are written) and, when verifying, the
// streams its bytes are hashed into.
struct Lane {
  uint32_t width = 1;
  uint32_t element_bytes = 16;
  size_t stride = 0;
  const std::byte* chunk[2] = {};  // both the one column's when width is 1
  std::byte* destination = nullptr;
  ChecksumStream* streams = nullptr;  // width of them; null unless verifying

  size_t Bytes(uint32_t frames) const { return size_t{frames} * element_bytes; }
  std::byte* Row(uint32_t frame) const { return destination + size_t{frame} * stride; }
};

// Hashes and copies in one pass over the bytes where a fused kernel exists:
// a contiguous destination, a rotation column, or a pair of them.
bool HashAndMoveFused(const Lane& lane, const FrameWindow& window) {
  const std::byte* a = lane.chunk[0] + lane.Bytes(window.lo);
  const size_t bytes = lane.Bytes(window.hi - window.lo);
  std::byte* out = lane.Row(window.lo);
  if (lane.width == 2) {
    lane.streams[0].UpdatePairAndInterleave16(
        lane.streams[1], a, lane.chunk[1] + lane.Bytes(window.lo), bytes, out, lane.stride);
  } else if (lane.stride == lane.element_bytes) {
    lane.streams[0].UpdateAndCopy(a, bytes, out);
  } else if (lane.element_bytes == 16) {
    lane.streams[0].UpdateAndScatter16(a, bytes, out, lane.stride);
  } else {
    return false;
  }
  return true;
}

// Frames window.lo..hi of the lane: hashed when verifying, the asked ones
// copied out.
void Move(const Lane& lane, const FrameWindow& window) {
  if (lane.streams != nullptr) {
    if (window.all_asked() && HashAndMoveFused(lane, window)) return;
    for (uint32_t k = 0; k < lane.width; ++k) {
      lane.streams[k].Update(lane.chunk[k] + lane.Bytes(window.lo),
                             lane.Bytes(window.hi - window.lo));
    }
  }
  const uint32_t lo = window.copy_lo();
  const uint32_t hi = window.copy_hi();
  if (lo >= hi) return;
  if (lane.width == 2) {
    ScatterColumnPair16(lane.chunk[0] + lane.Bytes(lo), lane.chunk[1] + lane.Bytes(lo), hi - lo,
                        lane.Row(lo), lane.stride);
  } else {
    CopyFrames(lane.chunk[0] + lane.Bytes(lo), hi - lo, lane.element_bytes, lane.Row(lo),
               lane.stride);
  }
}

// The lanes one pass of a block moves together: one contiguous (joint-major)
// column, or every strided (frame-major) lane.
struct Pass {
  size_t first = 0;
  size_t end = 0;
  bool contiguous = false;
};

// Two strided rotation columns whose frame-major rows sit side by side.
bool AdjacentRows(const ColumnRead& a, const ColumnRead& b) {
  return !a.contiguous() && a.element_bytes == 16 && b.element_bytes == 16 &&
         a.destination_stride == b.destination_stride && b.destination == a.destination + 16;
}

// The plan's columns as lanes into *lanes: the contiguous columns one lane
// each, then the strided ones, adjacent rotation rows paired. Returns how many
// lanes are contiguous.
size_t PlanLanes(std::span<const ColumnRead> columns, std::vector<ColumnLane>* lanes) {
  lanes->clear();
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i].contiguous()) lanes->push_back({static_cast<uint32_t>(i), 1});
  }
  const size_t contiguous = lanes->size();
  for (size_t i = 0; i < columns.size();) {
    if (columns[i].contiguous()) {
      ++i;
      continue;
    }
    const uint32_t width =
        i + 1 < columns.size() && AdjacentRows(columns[i], columns[i + 1]) ? 2 : 1;
    lanes->push_back({static_cast<uint32_t>(i), width});
    i += width;
  }
  return contiguous;
}

// The executor of one plan, block by block. In each block every contiguous
// column is a pass of its own, through its frames in file order: one
// sequential stream per column (going across the columns every 4 KiB defeats
// the hardware prefetchers: out of cache that cost 2.2x a copy of the same
// bytes, bench/python). The strided columns then make one pass, tile by tile
// across all of them, so that the output rows being filled stay in cache.
// When verifying, a pass walks the checksum units that hold the asked frames
// (spec 3.7), each unit checked as soon as it has been copied; only the asked
// frames are written.
class BlockWalk {
 public:
  BlockWalk(const MotionAccess& motion, ReadScratch& scratch)
      : motion_(motion),
        columns_(scratch.plan.columns()),
        frames_(scratch.plan.frames),
        units_(ChecksumUnitsOf(motion.entry.flags, motion.entry.block_frames)),
        streams_(scratch.plan.verify ? scratch.streams.data() : nullptr),
        contiguous_lanes_(PlanLanes(columns_, &scratch.lanes)),
        lanes_(scratch.lanes) {}

  Status ReadBlock(uint32_t block) {
    const BlockSpan span = BlockSpanOf(motion_.entry.frame_count, motion_.entry.block_frames, block,
                                       frames_.begin, frames_.end);
    for (size_t k = 0; k < contiguous_lanes_; ++k) {
      const Status status = ReadPass({k, k + 1, true}, block, span);
      if (!status.ok()) return status;
    }
    if (contiguous_lanes_ == lanes_.size()) return Status::Ok();
    return ReadPass({contiguous_lanes_, lanes_.size(), false}, block, span);
  }

 private:
  Status ReadPass(const Pass& pass, uint32_t block, const BlockSpan& span) {
    if (streams_ == nullptr) {
      MoveTiles(pass, block, span, {span.copy_lo, span.copy_hi, span.copy_lo, span.copy_hi});
      return Status::Ok();
    }
    const UnitRange units = UnitsHolding(units_, span);
    const size_t first_column = lanes_[pass.first].first;
    const size_t end_column = lanes_[pass.end - 1].first + lanes_[pass.end - 1].width;
    for (uint32_t unit = units.first; unit <= units.last; ++unit) {
      const FrameSpan frames = ChecksumUnitFrames(units_, unit, span.valid);
      for (size_t i = first_column; i < end_column; ++i) {
        if (columns_[i].contiguous() == pass.contiguous) {
          streams_[i].Reset(ChecksumUnitSeed(units_, columns_[i].column, block, unit));
        }
      }
      MoveTiles(pass, block, span, {frames.lo, frames.hi, span.copy_lo, span.copy_hi});
      for (size_t i = first_column; i < end_column; ++i) {
        const ColumnRead& read = columns_[i];
        if (read.contiguous() == pass.contiguous &&
            streams_[i].Finish() !=
                StoredUnitChecksum(motion_, units_, read.ref.ordinal, block, unit)) {
          return UnitMismatch(motion_, read.ref, units_, {read.column, block, unit});
        }
      }
    }
    return Status::Ok();
  }

  // The pass's lanes over `window`: a contiguous column at once, strided
  // lanes kTileFrames at a time.
  void MoveTiles(const Pass& pass, uint32_t block, const BlockSpan& span,
                 const FrameWindow& window) {
    const uint32_t tile_frames = pass.contiguous ? window.hi - window.lo : kTileFrames;
    for (uint32_t tile = window.lo; tile < window.hi; tile += tile_frames) {
      const FrameWindow part{tile, std::min(window.hi, tile + tile_frames), window.asked_lo,
                             window.asked_hi};
      for (size_t k = pass.first; k < pass.end; ++k) Move(LaneOf(lanes_[k], block, span), part);
    }
  }

  Lane LaneOf(const ColumnLane& columns, uint32_t block, const BlockSpan& span) const {
    const ColumnRead& read = columns_[columns.first];
    Lane lane;
    lane.width = columns.width;
    lane.element_bytes = read.element_bytes;
    lane.stride = read.destination_stride;
    lane.destination = read.destination + (std::ptrdiff_t{span.first} - frames_.begin) *
                                              std::ptrdiff_t(read.destination_stride);
    lane.chunk[0] = read.chunk(block);
    lane.chunk[1] = columns_[columns.first + columns.width - 1].chunk(block);
    lane.streams = streams_ != nullptr ? streams_ + columns.first : nullptr;
    return lane;
  }

  const MotionAccess& motion_;
  const std::span<const ColumnRead> columns_;
  const FrameRange frames_;
  const ChecksumUnits units_;
  ChecksumStream* const streams_;  // one per column; null unless verifying
  const size_t contiguous_lanes_;  // the first lanes_
  const std::span<const ColumnLane> lanes_;
};

}  // namespace

uint64_t StoredUnitChecksum(const MotionAccess& motion, const ChecksumUnits& units,
                            uint32_t ordinal, uint32_t block, uint32_t unit) {
  uint64_t value;
  std::memcpy(
      &value,
      motion.table() +
          ChecksumUnitIndex(units, ordinal, motion.entry.block_count, block, unit) * sizeof(value),
      sizeof(value));
  return value;
}

Status UnitMismatch(const MotionAccess& motion, const ColumnRef& ref, const ChecksumUnits& units,
                    const UnitPlace& place) {
  const auto [column, block, unit] = place;
  const uint32_t block_frames = motion.entry.block_frames;
  const FrameSpan frames = ChecksumUnitFrames(
      units, unit, BlockValidFrames(motion.entry.frame_count, block_frames, block));
  const std::byte* at =
      ref.base + uint64_t{block} * ref.block_stride + uint64_t{frames.lo} * ref.element_bytes;
  std::string where = "column " + std::to_string(column) + " block " + std::to_string(block);
  if (units.striped) {
    const uint64_t first = FirstFrameOfBlock(block, block_frames);
    where +=
        " frames " + std::to_string(first + frames.lo) + ":" + std::to_string(first + frames.hi);
  }
  return Status::Corruption(motion.Where(motion.FileOffset(at), where) + "checksum mismatch");
}

Status ReadUncompressed(const MotionAccess& motion, ReadScratch& scratch) {
  if (scratch.plan.verify && scratch.streams.size() < scratch.plan.column_count) {
    scratch.streams.resize(scratch.plan.column_count);
  }
  BlockWalk walk(motion, scratch);
  const BlockRange blocks = BlocksHolding(scratch.plan.frames, motion.entry.block_frames);
  for (uint32_t block = blocks.first; block <= blocks.last; ++block) {
    const Status status = walk.ReadBlock(block);
    if (!status.ok()) return status;
  }
  return Status::Ok();
}

}  // namespace mocapdb::internal
