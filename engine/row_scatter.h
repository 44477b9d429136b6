// The copy kernels of a read (the leaves the executors call): a column's
// frames copied to a strided destination, a constant repeated, and the row
// scatter, the transpose at the heart of a frame-major Get. Columns store one
// joint's quaternions contiguously; a frame-major pose buffer wants them
// `stride` bytes apart. Internal to engine/.
//
// The two-column form moves two joints at once: 32-byte loads of two frames
// from each column become 32-byte stores of two joints per frame (an AVX2
// 2x2 block transpose when the CPU has it, chosen at first use), so the copy
// runs at the machine's load/store width rather than one element at a time.
// Thread safety: pure functions.
#pragma once

#include <cstddef>
#include <cstdint>

namespace mocapdb::internal {

// Copies `count` elements of `element_bytes` (16 or 12) from `source`
// (contiguous) to `destination`, `stride` bytes apart.
void CopyFrames(const std::byte* source, uint32_t count, uint32_t element_bytes,
                std::byte* destination, size_t stride);

// Writes the one element at `value` `count` times, `stride` bytes apart.
void FillFrames(const std::byte* value, uint32_t count, uint32_t element_bytes,
                std::byte* destination, size_t stride);

// For i < count: a + 16 i goes to out + i stride and b + 16 i to out + i stride + 16.
// REQUIRES: the sources do not overlap the destinations.
void ScatterColumnPair16(const std::byte* a, const std::byte* b, uint32_t count, std::byte* out,
                         size_t stride);

}  // namespace mocapdb::internal
