#include "engine/uncompressed_read.h"

#include <algorithm>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "engine/row_scatter.h"

namespace mocapdb::internal {
namespace ff = file_format;
namespace {

// Frames per tile of the frame-major verify-and-copy loop: a multiple of 16
// frames keeps every tile a whole number of 64-byte checksum stripes for
// Quats (16 B) and Vec3s (12 B), so the streams advance in place; 256 frames
// (4 KiB per column) measured best for 38 joints: smaller tiles pay the
// per-call cost of the streams, larger ones spill the output rows from L2.
constexpr uint32_t kTileFrames = 256;

// Two rotation columns whose frame-major rows sit side by side: they are
// moved together (row_scatter.h).
bool AdjacentQuatRows(const ColumnRead& a, const ColumnRead& b) {
  return a.element_bytes == 16 && b.element_bytes == 16 &&
         a.destination_stride == b.destination_stride && b.destination == a.destination + 16;
}

// Checksums (when verifying) and copies frames [lo, hi) of one chunk for one
// read, `copy_lo`..`copy_hi` of them into the output; one pass over the bytes.
void StreamChunkPart(const ColumnRead& read, const std::byte* chunk, uint32_t lo, uint32_t hi,
                     uint32_t copy_lo, uint32_t copy_hi, std::byte* block_destination,
                     ChecksumStream* stream) {
  const uint32_t a = std::max(lo, copy_lo);
  const uint32_t b = std::min(hi, copy_hi);
  const std::byte* source = chunk + size_t{lo} * read.element_bytes;
  const size_t bytes = size_t{hi - lo} * read.element_bytes;
  std::byte* destination = block_destination + size_t{a} * read.destination_stride;
  if (stream != nullptr && a == lo && b == hi) {
    if (read.destination_stride == read.element_bytes) {
      stream->UpdateAndCopy(source, bytes, destination);
      return;
    }
    if (read.element_bytes == 16) {
      stream->UpdateAndScatter16(source, bytes, destination, read.destination_stride);
      return;
    }
  }
  if (stream != nullptr) stream->Update(source, bytes);
  if (a < b) {
    CopyFrames(chunk + size_t{a} * read.element_bytes, b - a, read.element_bytes, destination,
               read.destination_stride);
  }
}

// Copies frames [lo, hi) of one block for every read, not verifying, in one
// pass over the columns, adjacent rotation rows two at a time: a read whose
// asked frames fit one tile (a small Get) needs none of CopyBlockSpan's
// passes, whose per-column tests were a quarter of the executor's
// instructions for 8 frames x 8 joints.
void CopyTile(std::span<const ColumnRead> columns, uint32_t block, std::ptrdiff_t first_offset,
              uint32_t lo, uint32_t hi) {
  const uint32_t count = hi - lo;
  for (size_t i = 0; i < columns.size(); ++i) {
    const ColumnRead& read = columns[i];
    const std::byte* source = read.chunk(block) + size_t{lo} * read.element_bytes;
    std::byte* destination = read.destination + (first_offset + std::ptrdiff_t{lo}) *
                                                    std::ptrdiff_t(read.destination_stride);
    if (i + 1 < columns.size() && AdjacentQuatRows(read, columns[i + 1])) {
      ScatterColumnPair16(source, columns[i + 1].chunk(block) + size_t{lo} * 16, count, destination,
                          read.destination_stride);
      ++i;
      continue;
    }
    CopyFrames(source, count, read.element_bytes, destination, read.destination_stride);
  }
}

// Copies frames [lo, hi) of one block for every read (only those inside
// [copy_lo, copy_hi) reach the output), feeding each read's stream when
// verifying. Columns with a contiguous destination (joint-major output) stream
// their span at once; strided ones (frame-major) go tile by tile across all
// columns so that the output rows being filled stay in cache, two adjacent
// rotation columns at a time.
// With contiguous=false the contiguous columns are skipped (the caller did them).
void CopyBlockSpan(std::span<const ColumnRead> columns, ChecksumStream* streams, uint32_t block,
                   std::ptrdiff_t first_offset, uint32_t lo, uint32_t hi, uint32_t copy_lo,
                   uint32_t copy_hi, bool contiguous = true) {
  auto stream_of = [&](size_t i) { return streams != nullptr ? &streams[i] : nullptr; };
  // Frame `first` of this block would land at read.destination + first_offset *
  // stride (it may lie before the buffer when the range starts inside the
  // block; only frames >= copy_lo are written).
  auto block_destination = [&](const ColumnRead& read) {
    return read.destination + first_offset * std::ptrdiff_t(read.destination_stride);
  };
  bool strided = false;
  for (size_t i = 0; i < columns.size(); ++i) {
    const ColumnRead& read = columns[i];
    if (!read.contiguous()) {
      strided = true;
      continue;
    }
    if (!contiguous) continue;
    StreamChunkPart(read, read.chunk(block), lo, hi, copy_lo, copy_hi, block_destination(read),
                    stream_of(i));
  }
  for (uint32_t tile = lo; strided && tile < hi; tile += kTileFrames) {
    const uint32_t tile_end = std::min(hi, tile + kTileFrames);
    for (size_t i = 0; i < columns.size();) {
      const ColumnRead& read = columns[i];
      if (read.contiguous()) {
        ++i;
        continue;
      }
      const std::byte* chunk = read.chunk(block);
      std::byte* destination = block_destination(read);
      if (i + 1 < columns.size() && AdjacentQuatRows(read, columns[i + 1])) {
        const ColumnRead& next = columns[i + 1];
        const std::byte* next_chunk = next.chunk(block);
        const uint32_t a = std::max(tile, copy_lo);
        const uint32_t b = std::min(tile_end, copy_hi);
        const size_t bytes = size_t{tile_end - tile} * 16;
        if (streams != nullptr && a == tile && b == tile_end) {
          streams[i].UpdatePairAndInterleave16(
              streams[i + 1], chunk + size_t{tile} * 16, next_chunk + size_t{tile} * 16, bytes,
              destination + size_t{tile} * read.destination_stride, read.destination_stride);
        } else {
          if (streams != nullptr) {
            streams[i].Update(chunk + size_t{tile} * 16, bytes);
            streams[i + 1].Update(next_chunk + size_t{tile} * 16, bytes);
          }
          if (a < b) {
            ScatterColumnPair16(chunk + size_t{a} * 16, next_chunk + size_t{a} * 16, b - a,
                                destination + size_t{a} * read.destination_stride,
                                read.destination_stride);
          }
        }
        i += 2;
        continue;
      }
      StreamChunkPart(read, chunk, tile, tile_end, copy_lo, copy_hi, destination, stream_of(i));
      ++i;
    }
  }
}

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

Status UnitMismatch(const MotionAccess& motion, uint32_t column, const ColumnRef& ref,
                    uint32_t block, const ChecksumUnits& units, uint32_t unit) {
  uint32_t lo, hi;
  ChecksumUnitFrames(units, unit,
                     BlockValidFrames(motion.entry.frame_count, motion.entry.block_frames, block),
                     &lo, &hi);
  const std::byte* at =
      ref.base + uint64_t{block} * ref.block_stride + uint64_t{lo} * ref.element_bytes;
  std::string where = "column " + std::to_string(column) + " block " + std::to_string(block);
  if (units.striped) {
    const uint64_t first = uint64_t{block} * motion.entry.block_frames;
    where += " frames " + std::to_string(first + lo) + ":" + std::to_string(first + hi);
  }
  return Status::Corruption(motion.Where(motion.FileOffset(at), where) + "checksum mismatch");
}

// Uncompressed: block by block; when verifying, checksum unit by unit (the
// whole chunk, or the 256-frame stripes that hold the requested frames), each
// unit checked as soon as it has been copied.
Status ReadUncompressed(const MotionAccess& motion, ReadScratch& scratch) {
  const ff::MotionEntry& e = motion.entry;
  const uint32_t begin = scratch.plan.frames.begin;
  const uint32_t end = scratch.plan.frames.end;
  const uint32_t p = e.block_frames;
  const bool verify = scratch.plan.verify;
  const ChecksumUnits units = ChecksumUnitsOf(e.flags, p);
  const std::span<const ColumnRead> columns = scratch.plan.columns();
  if (verify && scratch.streams.size() < columns.size()) scratch.streams.resize(columns.size());
  for (uint32_t block = begin / p; block <= (end - 1) / p; ++block) {
    const BlockSpan span = BlockSpanOf(e.frame_count, p, block, begin, end);
    const uint32_t valid = span.valid;
    const uint32_t copy_lo = span.copy_lo;
    const uint32_t copy_hi = span.copy_hi;
    const std::ptrdiff_t first_offset = std::ptrdiff_t{span.first} - std::ptrdiff_t{begin};
    if (!verify) {
      if (copy_hi - copy_lo <= kTileFrames) {
        CopyTile(columns, block, first_offset, copy_lo, copy_hi);
      } else {
        CopyBlockSpan(columns, nullptr, block, first_offset, copy_lo, copy_hi, copy_lo, copy_hi);
      }
      continue;
    }
    // Verifying reads whole units; only the requested frames are copied.
    const uint32_t first_unit = copy_lo / units.frames;
    const uint32_t last_unit = (copy_hi - 1) / units.frames;
    // Contiguous (joint-major) destinations: column by column, each through
    // its units in file order, so that the bytes read are one sequential
    // stream per column. Going unit by unit across the columns jumps to the
    // next column every 4 KiB, which the hardware prefetchers do not follow:
    // out of cache it cost 2.2x a copy of the same bytes (bench/python).
    for (size_t i = 0; i < columns.size(); ++i) {
      const ColumnRead& read = columns[i];
      if (!read.contiguous()) continue;
      const std::byte* chunk = read.chunk(block);
      std::byte* destination =
          read.destination + first_offset * std::ptrdiff_t(read.destination_stride);
      for (uint32_t unit = first_unit; unit <= last_unit; ++unit) {
        uint32_t lo, hi;
        ChecksumUnitFrames(units, unit, valid, &lo, &hi);
        ChecksumStream& stream = scratch.streams[i];
        stream.Reset(ChecksumUnitSeed(units, read.column, block, unit));
        StreamChunkPart(read, chunk, lo, hi, copy_lo, copy_hi, destination, &stream);
        if (stream.Finish() != StoredUnitChecksum(motion, units, read.ref.ordinal, block, unit)) {
          return UnitMismatch(motion, read.column, read.ref, block, units, unit);
        }
      }
    }
    // Strided (frame-major) destinations: unit by unit across the columns, so
    // that the output rows being filled stay in cache.
    for (uint32_t unit = first_unit; unit <= last_unit; ++unit) {
      uint32_t lo, hi;
      ChecksumUnitFrames(units, unit, valid, &lo, &hi);
      for (size_t i = 0; i < columns.size(); ++i) {
        scratch.streams[i].Reset(ChecksumUnitSeed(units, columns[i].column, block, unit));
      }
      CopyBlockSpan(columns, scratch.streams.data(), block, first_offset, lo, hi, copy_lo, copy_hi,
                    /*contiguous=*/false);
      for (size_t i = 0; i < columns.size(); ++i) {
        if (columns[i].contiguous()) continue;  // done above
        if (scratch.streams[i].Finish() !=
            StoredUnitChecksum(motion, units, columns[i].ref.ordinal, block, unit)) {
          return UnitMismatch(motion, columns[i].column, columns[i].ref, block, units, unit);
        }
      }
    }
  }
  return Status::Ok();
}

}  // namespace mocapdb::internal
