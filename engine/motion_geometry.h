// The arithmetic of a motion's layout (spec/format.md sections 3.7 and 3.8):
// frame blocks, chunk sizes, which fragment holds which chunk, and where each
// chunk lies. Shared by the writer (to place chunks) and the reader (to check
// what it finds). Pure functions; internal to engine/.
#pragma once

#include <cstdint>
#include <vector>

#include "format/file_format.h"
#include "mocapdb/layout.h"
#include "mocapdb/motion.h"

namespace mocapdb::internal {

// The bytes a chunk of `raw` element bytes occupies (spec 3.7): a multiple of
// 64 from 33 bytes on, else 16 or 32, so that no chunk straddles a cache line
// and a chunk of one Quat does not take four times its size.
inline uint64_t ChunkBytes(uint64_t raw) {
  if (raw <= 16) return 16;
  if (raw <= 32) return 32;
  return file_format::RoundUp64(raw);
}
inline uint64_t QuatChunkBytes(uint32_t block_frames) {
  return ChunkBytes(uint64_t{block_frames} * 16);
}
inline uint64_t VecChunkBytes(uint32_t block_frames) {
  return ChunkBytes(uint64_t{block_frames} * 12);
}

// The units an uncompressed motion's chunks are checksummed in (spec 3.7):
// the whole chunk (version 1 entries), or stripes of kChecksumStripeFrames
// frames (entries with kFlagChecksumStripes), so that a verifying read of a
// few frames hashes only the stripes that hold them.
struct ChecksumUnits {
  uint32_t frames = 1;     // frames per unit
  uint32_t per_block = 1;  // units per chunk
  bool striped = false;
};
inline ChecksumUnits ChecksumUnitsOf(uint8_t flags, uint32_t block_frames) {
  if ((flags & file_format::kFlagChecksumStripes) == 0) return {block_frames, 1, false};
  constexpr uint32_t kStripe = file_format::kChecksumStripeFrames;
  return {kStripe, static_cast<uint32_t>((uint64_t{block_frames} + kStripe - 1) / kStripe), true};
}
inline uint64_t ChecksumUnitSeed(const ChecksumUnits& units, uint32_t column, uint32_t block,
                                 uint32_t unit) {
  return units.striped ? file_format::StripeSeed(column, block, unit)
                       : file_format::ChunkSeed(column, block);
}
// The index of (varying ordinal, block, unit) in the chunk checksum table.
inline uint64_t ChecksumUnitIndex(const ChecksumUnits& units, uint32_t ordinal,
                                  uint32_t block_count, uint32_t block, uint32_t unit) {
  return (uint64_t{ordinal} * block_count + block) * units.per_block + unit;
}
// Frames [lo, hi) counted from a block's first frame.
struct FrameSpan {
  uint32_t lo = 0;
  uint32_t hi = 0;
};
// The frames of `unit` in a block of `valid` frames (empty past them).
inline FrameSpan ChecksumUnitFrames(const ChecksumUnits& units, uint32_t unit, uint32_t valid) {
  const uint64_t first = uint64_t{unit} * units.frames;
  return {static_cast<uint32_t>(first < valid ? first : valid),
          static_cast<uint32_t>(first + units.frames < valid ? first + units.frames : valid)};
}

// Frame f of a motion stored in blocks of P frames lies in block f / P at
// offset f % P (mocapdb/layout.h: LocateFrame, which views ask too); block b
// starts at frame b P.
inline uint32_t FirstFrameOfBlock(uint32_t block, uint32_t block_frames) {
  return block * block_frames;
}

// The valid frames of block b of an n-frame motion: min(P, n - b P).
inline uint32_t BlockValidFrames(uint32_t frame_count, uint32_t block_frames, uint32_t block) {
  uint32_t left = frame_count - FirstFrameOfBlock(block, block_frames);
  return left < block_frames ? left : block_frames;
}

// The blocks [first, last] that hold frames [begin, end): begin / P to
// (end - 1) / P. REQUIRES: begin < end.
struct BlockRange {
  uint32_t first = 0;
  uint32_t last = 0;
};
inline BlockRange BlocksHolding(FrameRange frames, uint32_t block_frames) {
  return {LocateFrame(frames.begin, block_frames).block,
          LocateFrame(frames.end - 1, block_frames).block};
}

// What a read of frames [begin, end) takes of block `block`: the block's first
// frame, its valid frames, and the asked frames [copy_lo, copy_hi) counted
// from the block's start.
struct BlockSpan {
  uint32_t first = 0;
  uint32_t valid = 0;
  uint32_t copy_lo = 0;
  uint32_t copy_hi = 0;
};
inline BlockSpan BlockSpanOf(uint32_t frame_count, uint32_t block_frames, uint32_t block,
                             uint32_t begin, uint32_t end) {
  BlockSpan span;
  span.first = FirstFrameOfBlock(block, block_frames);
  span.valid = BlockValidFrames(frame_count, block_frames, block);
  span.copy_lo = (begin > span.first ? begin : span.first) - span.first;
  const uint32_t stop = span.first + span.valid;
  span.copy_hi = (end < stop ? end : stop) - span.first;
  return span;
}

// The checksum units [first, last] that hold a block's asked frames.
// REQUIRES: span.copy_lo < span.copy_hi.
struct UnitRange {
  uint32_t first = 0;
  uint32_t last = 0;
};
inline UnitRange UnitsHolding(const ChecksumUnits& units, const BlockSpan& span) {
  return {span.copy_lo / units.frames, (span.copy_hi - 1) / units.frames};
}

// P: the frames per block a motion of n frames is stored with (1 for a
// blocked layout that names none, which no writer accepts).
uint32_t BlockFramesFor(AccessMode mode, uint32_t frames_per_block, uint32_t frame_count);
// B = ceil(n / P).
inline uint32_t BlockCountFor(uint32_t frame_count, uint32_t block_frames) {
  return static_cast<uint32_t>((uint64_t{frame_count} + block_frames - 1) / block_frames);
}
// F: the paper's fragment count (for B blocks of an m-joint motion).
uint64_t FragmentCountFor(AccessMode mode, uint32_t joint_count, uint32_t block_count);
// Is `mode` (as stored in an entry, or given to a writer) one of the four?
inline bool KnownAccessMode(uint8_t mode) {
  return mode <= static_cast<uint8_t>(AccessMode::kByJointAndFrame);
}
// Is this a mode cut into blocks of frames (ByFrame, ByJointAndFrame)?
inline bool FrameBlocks(AccessMode mode) {
  return mode == AccessMode::kByFrame || mode == AccessMode::kByJointAndFrame;
}
// Is this a mode whose fragments are one joint's (ByJoint, ByJointAndFrame)?
inline bool JointFragments(AccessMode mode) {
  return mode == AccessMode::kByJoint || mode == AccessMode::kByJointAndFrame;
}

// The fragment holding column c (rotation columns 0..m-1, then translations)
// in block b.
inline uint32_t FragmentOf(AccessMode mode, uint32_t column, uint32_t joint_count, uint32_t block,
                           uint32_t block_count) {
  uint32_t joint = column < joint_count ? column : 0;
  switch (mode) {
    case AccessMode::kFullAccess:
      return 0;
    case AccessMode::kByFrame:
      return block;
    case AccessMode::kByJoint:
      return joint;
    case AccessMode::kByJointAndFrame:
      return joint * block_count + block;
  }
  return 0;
}

// The inverse of FragmentOf: the joint and the block fragment f holds (joint 0
// when fragments are not one joint's, block 0 when there are no blocks).
struct FragmentPlace {
  uint32_t joint = 0;
  uint32_t block = 0;
};
inline FragmentPlace PlaceOfFragment(AccessMode mode, uint64_t fragment, uint32_t block_count) {
  const auto f = static_cast<uint32_t>(fragment);
  switch (mode) {
    case AccessMode::kFullAccess:
      return {};
    case AccessMode::kByFrame:
      return {0, f};
    case AccessMode::kByJoint:
      return {f, 0};
    case AccessMode::kByJointAndFrame:
      return {f / block_count, f % block_count};
  }
  return {};
}

// What one fragment holds: `quat_chunks` Quat chunks then `vec_chunks` Vec3
// chunks of `frames` frames each.
struct FragmentShape {
  uint32_t frames = 0;
  uint32_t quat_chunks = 0;
  uint32_t vec_chunks = 0;
  uint64_t raw_size() const {
    return quat_chunks * QuatChunkBytes(frames) + vec_chunks * VecChunkBytes(frames);
  }
  // The bytes of the compression stream (spec 5.2): elements only, no padding.
  uint64_t stream_size() const {
    return uint64_t{frames} * (16 * uint64_t{quat_chunks} + 12 * uint64_t{vec_chunks});
  }
};

// The shape of the fragment of joint `joint` (ByJoint*) or of any block
// (FullAccess, ByFrame), from the counts of varying columns.
FragmentShape ShapeOfFragment(AccessMode mode, uint32_t block_frames, uint32_t joint,
                              bool joint_varying, uint32_t varying_quats, uint32_t varying_vecs);

// Where every column of a motion goes.
struct ColumnPlan {
  bool constant = false;
  uint32_t ordinal = 0;             // varying ordinal, or constant index
  uint64_t offset_in_fragment = 0;  // varying: inside its (raw) fragment
  uint64_t data_offset = 0;         // varying, uncompressed: chunk (c, 0) in the data region
  uint64_t block_stride = 0;        // varying, uncompressed
};

struct MotionPlan {
  uint32_t block_frames = 1;  // P
  uint32_t block_count = 0;   // B
  uint64_t fragment_count = 0;
  uint32_t varying_quats = 0;
  uint32_t varying_vecs = 0;
  std::vector<ColumnPlan> columns;  // m + t
  uint64_t data_length = 0;         // uncompressed data region
};

// REQUIRES: constant.size() == m + t, m >= 1, the layout valid.
MotionPlan PlanMotion(const Layout& layout, uint32_t frame_count, uint32_t joint_count,
                      const std::vector<bool>& constant);

}  // namespace mocapdb::internal
