#include "engine/chunk_fill.h"

#include <cstring>

#include "engine/motion_geometry.h"

namespace mocapdb::internal {

const std::byte* ColumnElement(const Motion& motion, uint32_t column, uint32_t frame) {
  uint32_t joints = static_cast<uint32_t>(motion.joint_count());
  if (column < joints) {
    return reinterpret_cast<const std::byte*>(&motion.rotation(frame, column));
  }
  return reinterpret_cast<const std::byte*>(&motion.translation(frame, column - joints));
}

bool ColumnIsConstant(const Motion& motion, uint32_t column, uint32_t element_bytes) {
  if (motion.frame_count == 0) return false;
  const std::byte* first = ColumnElement(motion, column, 0);
  for (uint32_t f = 1; f < motion.frame_count; ++f) {
    if (std::memcmp(ColumnElement(motion, column, f), first, element_bytes) != 0) return false;
  }
  return true;
}

void FillChunk(const Motion& motion, uint32_t column, uint32_t element_bytes, uint32_t block,
               uint32_t block_frames, bool repeat_last, std::byte* chunk) {
  const uint32_t first = FirstFrameOfBlock(block, block_frames);
  const uint32_t valid = BlockValidFrames(motion.frame_count, block_frames, block);
  for (uint32_t i = 0; i < valid; ++i) {
    std::memcpy(chunk + size_t{i} * element_bytes, ColumnElement(motion, column, first + i),
                element_bytes);
  }
  if (repeat_last && valid > 0) {
    for (uint32_t i = valid; i < block_frames; ++i) {
      std::memcpy(chunk + size_t{i} * element_bytes,
                  ColumnElement(motion, column, first + valid - 1), element_bytes);
    }
  }
}

}  // namespace mocapdb::internal
