#include "engine/uncompressed_write.h"

#include <cstring>

#include "engine/chunk_fill.h"
#include "format/checksum.h"

namespace mocapdb::internal {

void WriteUncompressedChunks(const Motion& motion, const MotionPlan& plan,
                             const ChecksumUnits& units, std::byte* data, std::byte* table) {
  const uint32_t joints = static_cast<uint32_t>(motion.joint_count());
  for (uint32_t c = 0; c < plan.columns.size(); ++c) {
    const ColumnPlan& column = plan.columns[c];
    if (column.constant) continue;
    const uint32_t element_bytes = c < joints ? 16 : 12;
    for (uint32_t b = 0; b < plan.block_count; ++b) {
      std::byte* chunk = data + column.data_offset + uint64_t{b} * column.block_stride;
      FillChunk(motion, c, element_bytes, b, plan.block_frames, false, chunk);
      const uint32_t valid = BlockValidFrames(motion.frame_count, plan.block_frames, b);
      for (uint32_t unit = 0; unit < units.per_block; ++unit) {
        const FrameSpan frames = ChecksumUnitFrames(units, unit, valid);
        uint64_t checksum = Checksum64(chunk + uint64_t{frames.lo} * element_bytes,
                                       uint64_t{frames.hi - frames.lo} * element_bytes,
                                       ChecksumUnitSeed(units, c, b, unit));
        std::memcpy(table + ChecksumUnitIndex(units, column.ordinal, plan.block_count, b, unit) *
                                sizeof(uint64_t),
                    &checksum, sizeof(checksum));
      }
    }
  }
}

}  // namespace mocapdb::internal
