// The bytes of a stored chunk, taken from an in-memory Motion: the one source
// of both writers (uncompressed_write.h, compressed_write.h). Internal to
// engine/.
#pragma once

#include <cstddef>
#include <cstdint>

#include "mocapdb/motion.h"

namespace mocapdb::internal {

// The element of column c (rotations 0..m-1, then translation slots) at frame
// f, as bytes (16 for a rotation, 12 for a translation).
const std::byte* ColumnElement(const Motion& motion, uint32_t column, uint32_t frame);

// Does column c hold one value in every frame (a constant column, spec 3.5)?
bool ColumnIsConstant(const Motion& motion, uint32_t column, uint32_t element_bytes);

// Writes block b of column c into `chunk`: the block's frames, then padding
// (left as it is, or copies of the last frame when `repeat_last`) up to P frames.
void FillChunk(const Motion& motion, uint32_t column, uint32_t element_bytes, uint32_t block,
               uint32_t block_frames, bool repeat_last, std::byte* chunk);

}  // namespace mocapdb::internal
