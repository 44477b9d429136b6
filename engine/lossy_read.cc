#include "engine/lossy_read.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <string>

#include "engine/motion_geometry.h"
#include "engine/row_scatter.h"
#include "lossy/fragment_codec.h"

namespace mocapdb::internal {
namespace ff = file_format;
namespace {

// One fragment opened for decoding: its reader and where its chunks go.
struct OpenedFragment {
  FragmentShape shape;
  lossy::LossyFragmentShape lossy_shape;
  std::optional<lossy::LossyFragmentReader> reader;
};

std::string FragmentWhere(const MotionAccess& motion, uint32_t index) {
  return motion.Where(
      motion.FileOffset(motion.table() + uint64_t{index} * sizeof(ff::FragmentDesc)),
      "fragment " + std::to_string(index));
}

Status OpenFragment(const MotionAccess& motion, uint32_t index, uint32_t joint, uint32_t block,
                    const VaryingCounts& counts, bool verify, OpenedFragment* out) {
  out->shape = ShapeOfStoredFragment(motion, joint, counts);
  ff::FragmentDesc desc;
  std::span<const std::byte> stored;
  MOCAPDB_RETURN_IF_ERROR(LocateFragment(motion, index, out->shape, &desc, &stored));
  out->lossy_shape = lossy::LossyFragmentShape{
      out->shape.quat_chunks + out->shape.vec_chunks, out->shape.quat_chunks,
      out->shape.raw_size() == 0
          ? 0
          : BlockValidFrames(motion.entry.frame_count, motion.entry.block_frames, block)};
  MOCAPDB_ASSIGN_OR_RETURN(
      lossy::LossyFragmentReader reader,
      lossy::LossyFragmentReader::Open(stored, out->lossy_shape,
                                       ff::FragmentSeed(index, desc.raw_length), desc.checksum,
                                       verify, [&] { return FragmentWhere(motion, index); }));
  out->reader.emplace(std::move(reader));
  return Status::Ok();
}

// The index of the chunk at `offset` of a fragment of `shape` (spec 3.7), or
// -1 when no chunk of that kind starts there.
int64_t ChunkIndex(const FragmentShape& shape, uint64_t offset, uint32_t element_bytes) {
  const uint64_t quat = QuatChunkBytes(shape.frames);
  const uint64_t vec = VecChunkBytes(shape.frames);
  if (element_bytes == 16) {
    if (offset % quat != 0 || offset / quat >= shape.quat_chunks) return -1;
    return static_cast<int64_t>(offset / quat);
  }
  const uint64_t first = uint64_t{shape.quat_chunks} * quat;
  if (offset < first || (offset - first) % vec != 0 || (offset - first) / vec >= shape.vec_chunks) {
    return -1;
  }
  return static_cast<int64_t>(shape.quat_chunks + (offset - first) / vec);
}

}  // namespace

Status ReadLossy(const MotionAccess& motion, ReadScratch& scratch) {
  const ff::MotionEntry& e = motion.entry;
  const uint32_t begin = scratch.plan.frames.begin;
  const uint32_t end = scratch.plan.frames.end;
  const uint32_t p = e.block_frames;
  const AccessMode mode = motion.mode();
  const std::span<ColumnRead> columns = scratch.plan.columns();
  auto fragment_of = [&](const ColumnRead& read, uint32_t block) {
    return FragmentOf(mode, read.column, e.joint_count, block, e.block_count);
  };
  if (JointFragments(mode)) {
    std::stable_sort(columns.begin(), columns.end(), [&](const ColumnRead& a, const ColumnRead& b) {
      return fragment_of(a, 0) < fragment_of(b, 0);
    });
  }
  thread_local std::vector<std::byte*> destinations;
  const VaryingCounts counts = CountVarying(motion);
  OpenedFragment opened;
  for (uint32_t block = begin / p; block <= (end - 1) / p; ++block) {
    const BlockSpan span = BlockSpanOf(e.frame_count, p, block, begin, end);
    for (size_t i = 0; i < columns.size();) {
      const uint32_t fragment = fragment_of(columns[i], block);
      size_t last = i;
      while (last < columns.size() && fragment_of(columns[last], block) == fragment) ++last;
      const uint32_t joint =
          JointFragments(mode) ? PlaceOfFragment(mode, fragment, e.block_count).joint : 0;
      MOCAPDB_RETURN_IF_ERROR(
          OpenFragment(motion, fragment, joint, block, counts, scratch.plan.verify, &opened));
      scratch.fragment.resize(opened.shape.raw_size());
      destinations.assign(opened.lossy_shape.columns, nullptr);
      for (size_t k = i; k < last; ++k) {
        const int64_t chunk =
            ChunkIndex(opened.shape, columns[k].ref.offset, columns[k].element_bytes);
        if (chunk < 0) {
          return Status::Corruption(
              motion.Where(e.extent_offset + uint64_t{columns[k].column} * sizeof(ff::ColumnDesc),
                           "column " + std::to_string(columns[k].column)) +
              "chunk outside its fragment");
        }
        destinations[chunk] = scratch.fragment.data() + columns[k].ref.offset;
      }
      MOCAPDB_RETURN_IF_ERROR(
          opened.reader->Decode(span.copy_lo, span.copy_hi, destinations, scratch.plan.verify,
                                [&] { return FragmentWhere(motion, fragment); }));
      for (size_t k = i; k < last; ++k) {
        const ColumnRead& read = columns[k];
        const std::byte* chunk = scratch.fragment.data() + read.ref.offset;
        CopyFrames(
            chunk + size_t{span.copy_lo} * read.element_bytes, span.copy_hi - span.copy_lo,
            read.element_bytes,
            read.destination + size_t{span.first + span.copy_lo - begin} * read.destination_stride,
            read.destination_stride);
      }
      i = last;
    }
  }
  if (scratch.fragment.capacity() > (uint64_t{64} << 20))
    std::vector<std::byte>().swap(scratch.fragment);
  return Status::Ok();
}

Status LoadLossyFragment(const MotionAccess& motion, uint32_t index, uint32_t joint,
                         const VaryingCounts& counts, bool verify, std::vector<std::byte>* raw) {
  const uint32_t block = PlaceOfFragment(motion.mode(), index, motion.entry.block_count).block;
  OpenedFragment opened;
  MOCAPDB_RETURN_IF_ERROR(OpenFragment(motion, index, joint, block, counts, verify, &opened));
  raw->assign(opened.shape.raw_size(), std::byte{0});
  std::vector<std::byte*> destinations(opened.lossy_shape.columns);
  const uint64_t quat = QuatChunkBytes(opened.shape.frames);
  const uint64_t vec = VecChunkBytes(opened.shape.frames);
  for (uint32_t c = 0; c < destinations.size(); ++c) {
    destinations[c] =
        raw->data() + (c < opened.shape.quat_chunks ? c * quat
                                                    : opened.shape.quat_chunks * quat +
                                                          (c - opened.shape.quat_chunks) * vec);
  }
  return opened.reader->Decode(0, opened.lossy_shape.valid_frames, destinations, verify,
                               [&] { return FragmentWhere(motion, index); });
}

Result<ff::LossyRecord> ReadLossyRecord(const MotionAccess& motion) {
  ff::LossyRecord record;
  const uint64_t at = motion.entry.table_offset - sizeof(record);  // CheckEntry: it fits
  std::memcpy(&record, motion.extent + at, sizeof(record));
  auto positive = [](float v) { return std::isfinite(v) && v > 0.0f; };
  auto measured = [](float v) { return std::isfinite(v) && v >= 0.0f; };
  const bool unit_ok = std::isnan(record.metres_per_unit) ||
                       (std::isfinite(record.metres_per_unit) && record.metres_per_unit > 0.0);
  if (!positive(record.bound) || !positive(record.shell) || !measured(record.max_error) ||
      !measured(record.p99_error) || record.p99_error > record.max_error || !unit_ok ||
      record.inherited > 1 || record.reserved != 0 ||
      (record.inherited == 0 && record.max_error > record.bound)) {
    return Status::Corruption(motion.Where(motion.entry.extent_offset + at, "lossy record") +
                              "a field outside its rule (spec/format.md 3.4.2)");
  }
  return record;
}

}  // namespace mocapdb::internal
