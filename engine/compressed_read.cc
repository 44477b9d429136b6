#include "engine/compressed_read.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include "engine/compression.h"
#include "engine/lossy_read.h"
#include "engine/motion_geometry.h"
#include "engine/row_scatter.h"
#include "format/checksum.h"

namespace mocapdb::internal {
namespace ff = file_format;
namespace {

bool JointVarying(const MotionAccess& motion, uint32_t joint) {
  ff::ColumnDesc desc;
  std::memcpy(&desc, motion.extent + uint64_t{joint} * sizeof(desc), sizeof(desc));
  return (desc.ordinal & ff::kConstantColumnBit) == 0;
}

}  // namespace

VaryingCounts CountVarying(const MotionAccess& motion) {
  VaryingCounts counts;
  for (uint32_t c = 0; c < motion.columns(); ++c) {
    ff::ColumnDesc desc;
    std::memcpy(&desc, motion.extent + uint64_t{c} * sizeof(desc), sizeof(desc));
    if ((desc.ordinal & ff::kConstantColumnBit) != 0) continue;
    (c < motion.entry.joint_count ? counts.quats : counts.vecs)++;
  }
  return counts;
}

FragmentShape ShapeOfStoredFragment(const MotionAccess& motion, uint32_t joint,
                                    const VaryingCounts& counts) {
  const ff::MotionEntry& e = motion.entry;
  if (e.block_count == 0) return FragmentShape{e.block_frames, 0, 0};
  return ShapeOfFragment(motion.mode(), e.block_frames, joint, JointVarying(motion, joint),
                         counts.quats, counts.vecs);
}

Status LocateFragment(const MotionAccess& motion, uint32_t index, const FragmentShape& shape,
                      ff::FragmentDesc* desc, std::span<const std::byte>* stored) {
  const ff::MotionEntry& e = motion.entry;
  const std::byte* at = motion.table() + uint64_t{index} * sizeof(*desc);
  std::memcpy(desc, at, sizeof(*desc));
  auto where = [&] {
    return motion.Where(motion.FileOffset(at), "fragment " + std::to_string(index));
  };
  if (shape.raw_size() > ff::kMaxRawFragmentBytes || desc->raw_length != shape.raw_size()) {
    return Status::Corruption(where() + "its size " + std::to_string(desc->raw_length) +
                              " does not follow from the layout");
  }
  if (desc->offset > e.data_length || desc->stored_length > e.data_length - desc->offset) {
    return Status::Corruption(where() + "compressed bytes outside the data region");
  }
  *stored = std::span<const std::byte>(motion.data() + desc->offset, desc->stored_length);
  return Status::Ok();
}

Status LoadFragment(const MotionAccess& motion, uint32_t index, uint32_t joint,
                    const VaryingCounts& counts, bool verify, std::vector<std::byte>* raw) {
  if (motion.lossy()) return LoadLossyFragment(motion, index, joint, counts, verify, raw);
  const FragmentShape shape = ShapeOfStoredFragment(motion, joint, counts);
  ff::FragmentDesc desc;
  std::span<const std::byte> stored;
  MOCAPDB_RETURN_IF_ERROR(LocateFragment(motion, index, shape, &desc, &stored));
  std::string where =
      motion.Where(motion.FileOffset(motion.table() + uint64_t{index} * sizeof(desc)),
                   "fragment " + std::to_string(index));
  if (verify && Checksum64(stored.data(), stored.size(),
                           ff::FragmentSeed(index, desc.raw_length)) != desc.checksum) {
    return Status::Corruption(where + "checksum mismatch");
  }
  raw->resize(desc.raw_length);
  if (desc.raw_length == 0) return Status::Ok();
  return DecompressFragment(stored, shape, *raw, where);
}

// Block by block; in each, the plan's columns in fragment order, each
// fragment checked and decompressed once into scratch.fragment, then the asked
// frames of its chunks copied out.
Status ReadCompressed(const MotionAccess& motion, ReadScratch& scratch) {
  const ff::MotionEntry& e = motion.entry;
  const uint32_t begin = scratch.plan.frames.begin;
  const uint32_t end = scratch.plan.frames.end;
  const uint32_t p = e.block_frames;
  const AccessMode mode = motion.mode();
  const std::span<ColumnRead> columns = scratch.plan.columns();
  auto joint_of = [&](const ColumnRead& read) {
    return read.column < e.joint_count ? read.column : 0u;
  };
  if (JointFragments(mode)) {
    std::stable_sort(columns.begin(), columns.end(), [&](const ColumnRead& a, const ColumnRead& b) {
      return joint_of(a) < joint_of(b);
    });
  }
  VaryingCounts counts = CountVarying(motion);
  const BlockRange blocks = BlocksHolding(scratch.plan.frames, p);
  for (uint32_t block = blocks.first; block <= blocks.last; ++block) {
    const BlockSpan span = BlockSpanOf(e.frame_count, p, block, begin, end);
    const uint32_t first = span.first;
    const uint32_t copy_lo = span.copy_lo;
    const uint32_t copy_hi = span.copy_hi;
    uint64_t loaded = UINT64_MAX;
    for (const ColumnRead& read : columns) {
      uint32_t joint = JointFragments(mode) ? joint_of(read) : 0;
      uint32_t fragment = FragmentOf(mode, read.column, e.joint_count, block, e.block_count);
      if (fragment != loaded) {
        MOCAPDB_RETURN_IF_ERROR(
            LoadFragment(motion, fragment, joint, counts, scratch.plan.verify, &scratch.fragment));
        loaded = fragment;
      }
      uint64_t chunk_bytes = read.element_bytes == 16 ? QuatChunkBytes(p) : VecChunkBytes(p);
      if (read.ref.offset > scratch.fragment.size() ||
          scratch.fragment.size() - read.ref.offset < chunk_bytes) {
        return Status::Corruption(
            motion.Where(e.extent_offset + uint64_t{read.column} * sizeof(ff::ColumnDesc),
                         "column " + std::to_string(read.column)) +
            "chunk outside its fragment");
      }
      const std::byte* chunk = scratch.fragment.data() + read.ref.offset;
      CopyFrames(chunk + size_t{copy_lo} * read.element_bytes, copy_hi - copy_lo,
                 read.element_bytes,
                 read.destination + size_t{first + copy_lo - begin} * read.destination_stride,
                 read.destination_stride);
    }
  }
  if (scratch.fragment.capacity() > (uint64_t{64} << 20))
    std::vector<std::byte>().swap(scratch.fragment);
  return Status::Ok();
}

}  // namespace mocapdb::internal
