// A stored motion: its entry in the entry table and the structures of its
// extent (spec/format.md sections 3.3 to 3.7). Included by file_format.h.
#pragma once

#include <cstddef>
#include <cstdint>

#include "format/checksum.h"

namespace mocapdb::file_format {

// spec 3.3. Position-independent: all offsets but extent_offset are relative
// to the extent, so a commit copies an unchanged entry byte for byte.
struct MotionEntry {
  uint64_t key_hash = 0;
  uint32_t key_offset = 0;
  uint32_t key_length = 0;
  uint32_t skeleton_id = 0;
  uint32_t frame_count = 0;
  uint32_t joint_count = 0;
  uint32_t translated_count = 0;
  uint32_t frames_per_block = 0;  // p as asked; 0 for FullAccess and ByJoint
  uint32_t block_frames = 0;      // P
  double frame_time = 0.0;
  uint8_t mode = 0;
  uint8_t compression = 0;
  uint8_t zstd_level = 0;
  uint8_t flags = 0;
  uint32_t block_count = 0;    // B
  uint32_t varying_count = 0;  // V
  uint32_t fragment_count = 0;
  uint64_t extent_offset = 0;
  uint64_t extent_length = 0;
  uint64_t constants_offset = 0;
  uint64_t table_offset = 0;
  uint64_t data_offset = 0;
  uint64_t data_length = 0;
  uint64_t header_checksum = 0;  // H(extent [0, table_offset), kHeader)
  uint64_t entry_checksum = 0;   // H(bytes [0, 120), kEntry)
};
static_assert(sizeof(MotionEntry) == 128);
static_assert(offsetof(MotionEntry, frame_time) == 40);
static_assert(offsetof(MotionEntry, mode) == 48);
static_assert(offsetof(MotionEntry, block_count) == 52);
static_assert(offsetof(MotionEntry, extent_offset) == 64);
static_assert(offsetof(MotionEntry, header_checksum) == 112);
static_assert(offsetof(MotionEntry, entry_checksum) == 120);
inline constexpr size_t kEntryChecksummedBytes = offsetof(MotionEntry, entry_checksum);

// spec 3.5: where column c lives.
struct ColumnDesc {
  uint64_t offset = 0;
  uint32_t block_stride16 = 0;  // bytes between consecutive blocks / 16 (uncompressed)
  uint32_t ordinal = 0;         // kConstantColumnBit | constant index, or varying ordinal
};
static_assert(sizeof(ColumnDesc) == 16);

// spec 3.7: one compressed fragment.
struct FragmentDesc {
  uint64_t offset = 0;  // relative to the data region
  uint32_t stored_length = 0;
  uint32_t raw_length = 0;
  uint64_t checksum = 0;  // H(stored bytes, FragmentSeed(index, raw_length))
};
static_assert(sizeof(FragmentDesc) == 24);

inline uint64_t ChunkSeed(uint32_t column, uint32_t block) {
  return Mix64(static_cast<uint64_t>(ChecksumSeed::kChunk) ^
               (uint64_t{column} << 32 | uint64_t{block}));
}
inline uint64_t StripeSeed(uint32_t column, uint32_t block, uint32_t stripe) {
  return Mix64(ChunkSeed(column, block) + stripe);
}
inline uint64_t FragmentSeed(uint32_t fragment, uint32_t raw_length) {
  return Mix64(static_cast<uint64_t>(ChecksumSeed::kFragment) ^
               (uint64_t{fragment} << 32 | uint64_t{raw_length}));
}

}  // namespace mocapdb::file_format
