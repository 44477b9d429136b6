#include "engine/motion_access.h"

#include <cstring>

#include "engine/motion_geometry.h"
#include "mocapdb/quaternion.h"

namespace mocapdb::internal {
namespace ff = file_format;

std::string MotionAccess::Where(uint64_t file_offset, const std::string& structure) const {
  return *path + ": offset " + std::to_string(file_offset) + " (motion '" + std::string(key) +
         "', " + structure + "): ";
}

Result<MotionAccess> CheckEntry(const ff::MotionEntry& e, uint32_t entry_index,
                                uint64_t entry_file_offset, const std::byte* base,
                                const EntryLimits& limits, const std::string& path,
                                bool verify_checksum, const std::string_view* wanted_key) {
  auto fail = [&](const std::string& what) {
    return Status::Corruption(path + ": offset " + std::to_string(entry_file_offset) +
                              " (motion entry " + std::to_string(entry_index) + "): " + what);
  };
  if (verify_checksum &&
      Checksum64(&e, ff::kEntryChecksummedBytes, ChecksumSeed::kEntry) != e.entry_checksum) {
    return fail("checksum mismatch");
  }
  // The extent and its regions.
  if (e.extent_offset < ff::kDataStart || e.extent_offset % ff::kAlignment != 0 ||
      e.extent_offset > limits.file_end || e.extent_length > limits.file_end - e.extent_offset) {
    return fail("extent outside the committed file");
  }
  uint64_t columns = uint64_t{e.joint_count} + e.translated_count;
  if (e.joint_count == 0 || e.constants_offset != columns * sizeof(ff::ColumnDesc) ||
      e.key_offset < e.constants_offset || e.key_length == 0 || e.key_length > ff::kMaxKeyLength ||
      uint64_t{e.key_offset} + e.key_length + LossyRecordBytes(e) > e.table_offset ||
      e.table_offset % ff::kAlignment != 0 || e.table_offset > e.data_offset ||
      e.data_offset % ff::kAlignment != 0 || e.data_offset > e.extent_length ||
      e.data_length > e.extent_length - e.data_offset) {
    return fail("inconsistent regions");
  }
  // Counts against the skeleton.
  if (e.skeleton_id >= limits.skeleton_count) return fail("unknown skeleton id");
  const ff::SkeletonDesc& skeleton = limits.skeletons[e.skeleton_id];
  if (skeleton.joint_count != e.joint_count || skeleton.translated_count != e.translated_count) {
    return fail("joint counts disagree with the skeleton");
  }
  // Layout arithmetic.
  if (!KnownAccessMode(e.mode) || e.compression > ff::kCompressionLossy ||
      (e.flags & ~ff::kKnownEntryFlags) != 0 ||
      ((e.flags & ff::kFlagLossy) != 0) != (e.compression == ff::kCompressionLossy) ||
      (e.compression == ff::kCompressionLossy && e.zstd_level != 0) ||
      ((e.flags & ff::kFlagRootTranslated) != 0 && e.translated_count == 0) ||
      ((e.flags & ff::kFlagChecksumStripes) != 0 && e.compression != ff::kCompressionNone)) {
    return fail("unknown mode, compression or flags");
  }
  auto mode = static_cast<AccessMode>(e.mode);
  bool blocked = FrameBlocks(mode);
  if (blocked != (e.frames_per_block != 0) ||
      e.block_frames != BlockFramesFor(mode, e.frames_per_block, e.frame_count) ||
      e.block_count != BlockCountFor(e.frame_count, e.block_frames) ||
      e.fragment_count != FragmentCountFor(mode, e.joint_count, e.block_count) ||
      e.varying_count > columns) {
    return fail("block or fragment counts do not follow from the layout");
  }
  // Counts are below 2^32 and stripes per block below 2^24: the product fits in 128 bits.
  unsigned __int128 table_bytes =
      e.compression != ff::kCompressionNone
          ? static_cast<unsigned __int128>(e.fragment_count) * sizeof(ff::FragmentDesc)
          : static_cast<unsigned __int128>(e.varying_count) * e.block_count *
                ChecksumUnitsOf(e.flags, e.block_frames).per_block * sizeof(uint64_t);
  if (table_bytes > e.data_offset - e.table_offset) return fail("table larger than its region");

  MotionAccess access = ResolveCheckedEntry(e, entry_index, base, path);
  if (wanted_key != nullptr && access.key == *wanted_key) return access;
  // The key bytes lie outside the checksummed entry: bytes that do not hash
  // to the entry's key hash are damage, even when a lookup passes by (the
  // slot that led here carries the wanted key's hash), never another key.
  if (Checksum64(access.key.data(), access.key.size(), ChecksumSeed::kKey) != e.key_hash) {
    return fail("the key bytes do not match the key hash");
  }
  if (wanted_key != nullptr) return Status::NotFound("another key with the same hash");
  return access;
}

MotionAccess ResolveCheckedEntry(const ff::MotionEntry& entry, uint32_t entry_index,
                                 const std::byte* base, const std::string& path) {
  MotionAccess access;
  access.entry = entry;
  ResolveCheckedEntryInPlace(entry_index, base, path, &access);
  return access;
}

Status ColumnRefused(const MotionAccess& motion, uint32_t column, const char* why) {
  return Status::Corruption(
      motion.Where(motion.entry.extent_offset + uint64_t{column} * sizeof(ff::ColumnDesc),
                   "column " + std::to_string(column)) +
      why);
}

Result<ColumnRef> ResolveColumn(const MotionAccess& motion, uint32_t column) {
  // Filled in place (one named result on every path): a ColumnRef written
  // field by field and then copied out whole stalls on the copy's loads.
  Result<ColumnRef> resolved(std::in_place);
  if (const char* why = CheckColumn(motion.space(), column, &*resolved)) {
    resolved = ColumnRefused(motion, column, why);
  }
  return resolved;
}

}  // namespace mocapdb::internal
