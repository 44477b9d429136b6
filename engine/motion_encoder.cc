#include "engine/motion_encoder.h"

#include <cstring>
#include <string>

#include "engine/chunk_fill.h"
#include "engine/compressed_write.h"
#include "engine/lossy_write.h"
#include "engine/motion_geometry.h"
#include "engine/motion_warnings.h"
#include "engine/uncompressed_write.h"

namespace mocapdb::internal {
namespace ff = file_format;

Status ValidatePut(std::string_view key, const Motion& motion, const Layout& layout) {
  if (key.empty() || key.size() > ff::kMaxKeyLength) {
    return Status::InvalidArgument("a key must have 1 to " + std::to_string(ff::kMaxKeyLength) +
                                   " bytes");
  }
  std::string what = "motion '" + std::string(key) + "': ";
  if (motion.skeleton == nullptr || motion.skeleton->joint_count() == 0) {
    return Status::InvalidArgument(what + "no skeleton");
  }
  if (motion.skeleton->joint_count() > 0x00FFFFFFu) {
    return Status::InvalidArgument(what + "too many joints");
  }
  if (motion.rotations.size() != size_t{motion.frame_count} * motion.joint_count() ||
      motion.translations.size() != size_t{motion.frame_count} * motion.translated_count()) {
    return Status::InvalidArgument(what + "rotations or translations do not match frame_count");
  }
  bool blocked = FrameBlocks(layout.mode);
  if (!KnownAccessMode(static_cast<uint8_t>(layout.mode)) ||
      (blocked && layout.frames_per_block == 0)) {
    return Status::InvalidArgument(what + "invalid layout " + LayoutName(layout));
  }
  if (layout.compression == Compression::kZstd &&
      (layout.zstd_level < 1 || layout.zstd_level > 22)) {
    return Status::InvalidArgument(what + "the zstd level must be 1 to 22");
  }
  if (static_cast<uint8_t>(layout.compression) > static_cast<uint8_t>(Compression::kLossy)) {
    return Status::InvalidArgument(what + "unknown compression");
  }
  return Status::Ok();
}

Result<EncodedMotion> EncodeMotion(std::string_view key, const Motion& motion, const Layout& layout,
                                   uint32_t skeleton_id, std::span<const std::string> warnings,
                                   const ff::LossyRecord* inherited) {
  const uint32_t joints = static_cast<uint32_t>(motion.joint_count());
  const uint32_t translated = static_cast<uint32_t>(motion.translated_count());
  const uint32_t columns = joints + translated;
  const uint32_t frames = motion.frame_count;
  const bool lossy = layout.compression == Compression::kLossy;
  const bool compressed = layout.compression == Compression::kZstd || lossy;
  auto element_bytes = [&](uint32_t c) { return c < joints ? 16u : 12u; };

  std::vector<bool> constant(columns);
  for (uint32_t c = 0; c < columns; ++c)
    constant[c] = ColumnIsConstant(motion, c, element_bytes(c));
  MotionPlan plan = PlanMotion(layout, frames, joints, constant);
  for (const ColumnPlan& column : plan.columns) {
    if (column.block_stride / 16 > UINT32_MAX || plan.fragment_count > UINT32_MAX) {
      return Status::InvalidArgument("motion '" + std::string(key) +
                                     "' is too large for its layout (fragments of more than "
                                     "64 GiB, or more than 2^32 fragments)");
    }
  }
  const uint32_t varying = plan.varying_quats + plan.varying_vecs;
  const uint32_t blocks = plan.block_count;
  const uint8_t flags =
      (motion.skeleton->joint(0).translation_slot == 0 ? ff::kFlagRootTranslated : 0) |
      (compressed ? 0 : ff::kFlagChecksumStripes) | (warnings.empty() ? 0 : ff::kFlagWarnings) |
      (lossy ? ff::kFlagLossy : 0);
  const std::vector<std::byte> warnings_record = EncodeWarnings(warnings);
  const ChecksumUnits units = ChecksumUnitsOf(flags, plan.block_frames);

  // The header region: column table, constants, key, warnings record, lossy record.
  uint64_t constants_offset = uint64_t{columns} * sizeof(ff::ColumnDesc);
  uint64_t constants_bytes = 0;
  for (uint32_t c = 0; c < columns; ++c) constants_bytes += constant[c] ? element_bytes(c) : 0;
  uint64_t key_offset = constants_offset + constants_bytes;
  const uint64_t lossy_bytes = lossy ? sizeof(ff::LossyRecord) : 0;
  uint64_t table_offset =
      ff::RoundUp64(key_offset + key.size() + warnings_record.size() + lossy_bytes);
  uint64_t table_bytes = compressed
                             ? plan.fragment_count * sizeof(ff::FragmentDesc)
                             : uint64_t{varying} * blocks * units.per_block * sizeof(uint64_t);
  uint64_t data_offset = ff::RoundUp64(table_offset + table_bytes);

  EncodedMotion out;
  std::vector<std::byte>& extent = out.extent;
  extent.assign(data_offset + (compressed ? 0 : plan.data_length), std::byte{0});

  uint64_t constant_at = constants_offset;
  for (uint32_t c = 0; c < columns; ++c) {
    const ColumnPlan& column = plan.columns[c];
    ff::ColumnDesc desc;
    if (column.constant) {
      desc.offset = constant_at - constants_offset;
      desc.ordinal = ff::kConstantColumnBit | column.ordinal;
      std::memcpy(extent.data() + constant_at, ColumnElement(motion, c, 0), element_bytes(c));
      constant_at += element_bytes(c);
    } else {
      desc.offset = compressed ? column.offset_in_fragment : column.data_offset;
      desc.block_stride16 = compressed ? 0 : static_cast<uint32_t>(column.block_stride / 16);
      desc.ordinal = column.ordinal;
    }
    std::memcpy(extent.data() + uint64_t{c} * sizeof(desc), &desc, sizeof(desc));
  }
  std::memcpy(extent.data() + key_offset, key.data(), key.size());
  if (!warnings_record.empty()) {
    std::memcpy(extent.data() + key_offset + key.size(), warnings_record.data(),
                warnings_record.size());
  }

  // One writer per storage kind.
  if (!compressed) {
    WriteUncompressedChunks(motion, plan, units, extent.data() + data_offset,
                            extent.data() + table_offset);
  } else {
    std::vector<ff::FragmentDesc> fragments;
    std::vector<std::byte> stored;
    if (lossy) {
      ff::LossyRecord record;
      MOCAPDB_RETURN_IF_ERROR(WriteLossyFragments(key, motion, layout, plan, constant, inherited,
                                                  &fragments, &stored, &record));
      std::memcpy(extent.data() + table_offset - lossy_bytes, &record, sizeof record);
    } else {
      MOCAPDB_RETURN_IF_ERROR(
          WriteCompressedFragments(key, motion, layout, plan, constant, &fragments, &stored));
    }
    // A motion of 0 frames has no fragments: fragments.data() may be null,
    // which memcpy may not be given even for 0 bytes.
    if (table_bytes > 0) std::memcpy(extent.data() + table_offset, fragments.data(), table_bytes);
    extent.insert(extent.end(), stored.begin(), stored.end());
    plan.data_length = stored.size();
  }
  extent.resize(ff::RoundUp64(extent.size()), std::byte{0});

  ff::MotionEntry& entry = out.entry;
  entry.key_hash = Checksum64(key.data(), key.size(), ChecksumSeed::kKey);
  entry.key_offset = static_cast<uint32_t>(key_offset);
  entry.key_length = static_cast<uint32_t>(key.size());
  entry.skeleton_id = skeleton_id;
  entry.frame_count = frames;
  entry.joint_count = joints;
  entry.translated_count = translated;
  bool blocked = FrameBlocks(layout.mode);
  entry.frames_per_block = blocked ? layout.frames_per_block : 0;
  entry.block_frames = plan.block_frames;
  entry.frame_time = motion.frame_time;
  entry.mode = static_cast<uint8_t>(layout.mode);
  entry.compression = lossy        ? ff::kCompressionLossy
                      : compressed ? ff::kCompressionZstdDeltaShuffle
                                   : ff::kCompressionNone;
  entry.zstd_level = compressed && !lossy ? static_cast<uint8_t>(layout.zstd_level) : 0;
  entry.flags = flags;
  entry.block_count = blocks;
  entry.varying_count = varying;
  entry.fragment_count = static_cast<uint32_t>(plan.fragment_count);
  entry.extent_length = extent.size();
  entry.constants_offset = constants_offset;
  entry.table_offset = table_offset;
  entry.data_offset = data_offset;
  entry.data_length = plan.data_length;
  entry.header_checksum = Checksum64(extent.data(), table_offset, ChecksumSeed::kHeader);
  return out;
}

void SealEntry(ff::MotionEntry* entry) {
  entry->entry_checksum = Checksum64(entry, ff::kEntryChecksummedBytes, ChecksumSeed::kEntry);
}

void PlaceEntry(ff::MotionEntry* entry, uint64_t extent_offset) {
  entry->extent_offset = extent_offset;
  SealEntry(entry);
}

}  // namespace mocapdb::internal
