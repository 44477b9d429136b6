// CRC-32C (Castagnoli), the checksum of the phase index (spec/phase-index.md).
// Uses the SSE4.2 instruction when the CPU has it, a table otherwise; both
// give the same value. Thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace mocapdb {

// Extends `crc` (0 to start) over `bytes`.
uint32_t Crc32c(std::span<const std::byte> bytes, uint32_t crc = 0);

}  // namespace mocapdb
