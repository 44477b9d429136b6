// MotionAccess: one stored motion's entry, checked (spec/format.md section
// 6.3) and resolved to pointers into the map. Building one reads the 128-byte
// entry and its key and allocates nothing. Internal to engine/.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "format/file_format.h"
#include "mocapdb/database.h"
#include "mocapdb/layout.h"
#include "mocapdb/status.h"

namespace mocapdb::internal {

struct MotionAccess {
  file_format::MotionEntry entry;  // a checked copy
  uint32_t entry_index = 0;
  const std::byte* extent = nullptr;  // in the map
  std::string_view key;               // in the map
  const std::string* path = nullptr;  // of the database, for messages

  AccessMode mode() const { return static_cast<AccessMode>(entry.mode); }
  bool compressed() const { return entry.compression != file_format::kCompressionNone; }
  uint32_t columns() const { return entry.joint_count + entry.translated_count; }
  const std::byte* data() const { return extent + entry.data_offset; }
  const std::byte* table() const { return extent + entry.table_offset; }
  const std::byte* constants() const { return extent + entry.constants_offset; }
  uint64_t constants_length() const { return entry.key_offset - entry.constants_offset; }
  uint64_t FileOffset(const std::byte* p) const {
    return entry.extent_offset + static_cast<uint64_t>(p - extent);
  }
  Layout layout() const;
  ColumnSpace space() const;
  // "db.mocap: offset 9000 (motion 'walk', column 3 block 0): " and similar.
  std::string Where(uint64_t file_offset, const std::string& structure) const;
};

// What the entry is checked against.
struct EntryLimits {
  uint64_t file_end = 0;
  uint64_t skeleton_count = 0;
  const file_format::SkeletonDesc* skeletons = nullptr;
};

// Checks `entry` (every field, spec 6.3; the checksum only if verify_checksum)
// and resolves it in the map at `base`. `entry_file_offset` names the entry in
// messages. The key bytes are checked against key_hash, or, when `wanted_key`
// is given (a lookup whose key hashed to key_hash), compared with it.
Result<MotionAccess> CheckEntry(const file_format::MotionEntry& entry, uint32_t entry_index,
                                uint64_t entry_file_offset, const std::byte* base,
                                const EntryLimits& limits, const std::string& path,
                                bool verify_checksum, const std::string_view* wanted_key = nullptr);
// The access of an entry CheckEntry has already accepted (no checks).
MotionAccess ResolveCheckedEntry(const file_format::MotionEntry& entry, uint32_t entry_index,
                                 const std::byte* base, const std::string& path);

// One column of a motion, checked against its regions.
struct ColumnRef {
  bool constant = false;
  uint32_t element_bytes = 16;      // 16 rotation, 12 translation
  uint32_t ordinal = 0;             // varying ordinal
  const std::byte* base = nullptr;  // constant: its value; uncompressed: chunk (c, 0)
  uint64_t offset = 0;              // as stored (compressed: inside the raw fragment)
  uint64_t block_stride = 0;        // uncompressed
};

// Checks column `column`'s descriptor against `space` and fills *ref; returns
// why it is refused (nullptr when it is fine). Allocates nothing.
// REQUIRES: column < joint_count + translated columns of the motion.
const char* CheckColumn(const ColumnSpace& space, uint32_t column, ColumnRef* ref);
// CheckColumn with the refusal as a Corruption naming the file offset.
Result<ColumnRef> ResolveColumn(const MotionAccess& motion, uint32_t column);

// The valid frames of block b: min(P, n - b P).
inline uint32_t BlockValidFrames(const file_format::MotionEntry& entry, uint32_t block) {
  uint32_t first = block * entry.block_frames;
  uint32_t left = entry.frame_count - first;
  return left < entry.block_frames ? left : entry.block_frames;
}

}  // namespace mocapdb::internal
