// MotionAccess: one stored motion's entry, checked (spec/format.md section
// 6.3) and resolved to pointers into the map. Building one reads the 128-byte
// entry and its key and allocates nothing. Internal to engine/.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "engine/motion_geometry.h"
#include "format/file_format.h"
#include "mocapdb/database.h"
#include "mocapdb/layout.h"
#include "mocapdb/quaternion.h"
#include "mocapdb/status.h"

namespace mocapdb::internal {

// The layout an entry was stored with (what a MotionRef carries).
inline Layout StoredLayoutOf(const file_format::MotionEntry& entry) {
  Layout layout;
  layout.mode = static_cast<AccessMode>(entry.mode);
  layout.frames_per_block = entry.frames_per_block;
  if (entry.compression == file_format::kCompressionZstdDeltaShuffle) {
    layout.compression = Compression::kZstd;
    layout.zstd_level = entry.zstd_level;
  } else if (entry.compression == file_format::kCompressionLossy) {
    layout.compression = Compression::kLossy;
  }
  return layout;
}
// The bytes of the lossy record at the end of an entry's header region (spec
// 3.4.2): its size with kFlagLossy, else 0.
inline uint64_t LossyRecordBytes(const file_format::MotionEntry& entry) {
  return (entry.flags & file_format::kFlagLossy) != 0 ? sizeof(file_format::LossyRecord) : 0;
}
// Where an entry's columns lie when its extent is mapped at `extent`, written
// field by field into *space wherever it lives (a ColumnSpace built on the
// stack and copied into place stalls on the copy's loads).
inline void FillColumnSpace(const file_format::MotionEntry& entry, const std::byte* extent,
                            ColumnSpace* space) {
  space->extent = extent;
  space->data = extent + entry.data_offset;
  space->constants = extent + entry.constants_offset;
  space->data_length = entry.data_length;
  space->constants_length = entry.key_offset - entry.constants_offset;
  space->joint_count = entry.joint_count;
  space->block_frames = entry.block_frames;
  space->block_count = entry.block_count;
  space->varying_count = entry.varying_count;
  space->compressed = entry.compression != file_format::kCompressionNone;
}

struct MotionAccess {
  file_format::MotionEntry entry;  // a checked copy
  uint32_t entry_index = 0;
  const std::byte* extent = nullptr;  // in the map, or its staged copy (read_advice.h)
  std::string_view key;               // in the map
  const std::string* path = nullptr;  // of the database, for messages

  AccessMode mode() const { return static_cast<AccessMode>(entry.mode); }
  bool compressed() const { return entry.compression != file_format::kCompressionNone; }
  bool lossy() const { return entry.compression == file_format::kCompressionLossy; }
  uint32_t columns() const { return entry.joint_count + entry.translated_count; }
  const std::byte* data() const { return extent + entry.data_offset; }
  const std::byte* table() const { return extent + entry.table_offset; }
  const std::byte* constants() const { return extent + entry.constants_offset; }
  uint64_t constants_length() const { return entry.key_offset - entry.constants_offset; }
  uint64_t FileOffset(const std::byte* p) const {
    return entry.extent_offset + static_cast<uint64_t>(p - extent);
  }
  Layout layout() const { return StoredLayoutOf(entry); }
  ColumnSpace space() const {
    ColumnSpace space;
    FillColumnSpace(entry, extent, &space);
    return space;
  }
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
// messages. The key bytes are checked against key_hash (Corruption when they
// do not hash to it); when `wanted_key` is given (a lookup whose key hashed to
// key_hash), sound key bytes that differ from it are NotFound (another key).
Result<MotionAccess> CheckEntry(const file_format::MotionEntry& entry, uint32_t entry_index,
                                uint64_t entry_file_offset, const std::byte* base,
                                const EntryLimits& limits, const std::string& path,
                                bool verify_checksum, const std::string_view* wanted_key = nullptr);
// The access of an entry CheckEntry has already accepted (no checks).
MotionAccess ResolveCheckedEntry(const file_format::MotionEntry& entry, uint32_t entry_index,
                                 const std::byte* base, const std::string& path);
// The same for an access whose `entry` is already filled in.
inline void ResolveCheckedEntryInPlace(uint32_t entry_index, const std::byte* base,
                                       const std::string& path, MotionAccess* access) {
  access->entry_index = entry_index;
  access->extent = base + access->entry.extent_offset;
  access->path = &path;
  access->key =
      std::string_view(reinterpret_cast<const char*>(access->extent + access->entry.key_offset),
                       access->entry.key_length);
}

// One column of a motion, checked against its regions.
struct ColumnRef {
  bool constant = false;
  uint32_t element_bytes = 16;      // 16 rotation, 12 translation
  uint32_t ordinal = 0;             // varying ordinal
  const std::byte* base = nullptr;  // constant: its value; uncompressed: chunk (c, 0)
  uint64_t offset = 0;              // as stored (compressed: inside the raw fragment)
  uint64_t block_stride = 0;        // uncompressed
};

// Checks column descriptors against one motion's regions (spec/format.md
// 6.3): what does not depend on the column (the chunk sizes, the last block)
// is worked out once, so a Get that checks every column it reads pays only
// the per-column part. Allocates nothing.
class ColumnChecker {
 public:
  explicit ColumnChecker(const ColumnSpace& space) : space_(space) { Prepare(); }
  explicit ColumnChecker(const MotionAccess& motion) {
    FillColumnSpace(motion.entry, motion.extent, &space_);
    Prepare();
  }

  // Checks column `column`'s descriptor and fills *ref; returns why it is
  // refused (nullptr when it is fine; *ref is then filled in full). Every
  // field is written once and the bounds are 64-bit arithmetic with overflow
  // checks (a 128-bit product spilled to the stack, and a zero-filled
  // ColumnRef written over again, cost about 50 instructions of a nine-column
  // plan).
  // REQUIRES: column < joint_count + translated columns of the motion.
  const char* Check(uint32_t column, ColumnRef* ref) const {
    file_format::ColumnDesc desc;
    std::memcpy(&desc, space_.extent + uint64_t{column} * sizeof(desc), sizeof(desc));
    const bool rotation = column < space_.joint_count;
    ref->element_bytes = rotation ? 16 : 12;
    ref->offset = desc.offset;
    // Views hand out `const Quat&` / `const Vec3&` into the map: keep them
    // aligned. (A mask, not %: the alignment is not a constant here, and a
    // 64-bit division was a tenth of a small Get.)
    static_assert(std::has_single_bit(alignof(Quat)) && std::has_single_bit(alignof(Vec3)));
    const uint64_t misalignment = rotation ? alignof(Quat) - 1 : alignof(Vec3) - 1;
    if ((desc.offset & misalignment) != 0) return "misaligned offset";
    if ((desc.ordinal & file_format::kConstantColumnBit) != 0) {
      ref->constant = true;
      ref->ordinal = 0;
      ref->block_stride = 0;
      if (desc.offset > space_.constants_length ||
          space_.constants_length - desc.offset < ref->element_bytes) {
        return "constant outside the constants region";
      }
      ref->base = space_.constants + desc.offset;
      return nullptr;
    }
    ref->constant = false;
    ref->ordinal = desc.ordinal;
    if (desc.ordinal >= space_.varying_count) return "varying ordinal out of range";
    if (space_.compressed) {
      // Checked against the fragment's raw size when the fragment is decoded.
      ref->block_stride = 0;
      ref->base = nullptr;
      return desc.offset > file_format::kMaxRawFragmentBytes ? "offset beyond any fragment"
                                                             : nullptr;
    }
    ref->block_stride = uint64_t{desc.block_stride16} * 16;
    if (space_.block_count > 0) {
      // The end of the last block's chunk, (B - 1) * stride + offset + chunk,
      // inside the data region.
      uint64_t end = 0;
      if (__builtin_mul_overflow(last_block_, ref->block_stride, &end) ||
          __builtin_add_overflow(end, desc.offset, &end) ||
          __builtin_add_overflow(end, rotation ? quat_chunk_ : vec_chunk_, &end) ||
          end > space_.data_length) {
        return "chunks outside the data region";
      }
    }
    ref->base = space_.data + desc.offset;
    return nullptr;
  }

 private:
  void Prepare() {
    quat_chunk_ = QuatChunkBytes(space_.block_frames);
    vec_chunk_ = VecChunkBytes(space_.block_frames);
    last_block_ = space_.block_count > 0 ? space_.block_count - 1 : 0;
  }

  ColumnSpace space_;
  uint64_t quat_chunk_ = 0;
  uint64_t vec_chunk_ = 0;
  uint64_t last_block_ = 0;
};

// One column checked on its own (a view, a Sampler's columns).
inline const char* CheckColumn(const ColumnSpace& space, uint32_t column, ColumnRef* ref) {
  return ColumnChecker(space).Check(column, ref);
}

// The Corruption for column `column`, refused by a ColumnChecker for `why`,
// naming the descriptor's file offset. Out of line: only damage reaches it.
Status ColumnRefused(const MotionAccess& motion, uint32_t column, const char* why);

// CheckColumn with the refusal as a Corruption naming the file offset.
Result<ColumnRef> ResolveColumn(const MotionAccess& motion, uint32_t column);

}  // namespace mocapdb::internal
