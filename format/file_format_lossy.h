// The structures of a lossy motion (spec/format.md sections 3.4.2 and 5.3):
// the lossy record in the header region and the fixed parts of a lossy
// fragment. Included by file_format.h.
#pragma once

#include <cstddef>
#include <cstdint>

#include "format/checksum.h"

namespace mocapdb::file_format {

// spec 3.4.2: after the warnings record (or the key), unaligned; 32 bytes.
struct LossyRecord {
  float bound = 0.0f;            // skeleton units
  float shell = 0.0f;            // skeleton units
  float max_error = 0.0f;        // skeleton units
  float p99_error = 0.0f;        // skeleton units
  double metres_per_unit = 0.0;  // NaN when unknown
  uint32_t inherited = 0;        // 1: relaid out from a lossy motion (errors summed)
  uint32_t reserved = 0;
};
static_assert(sizeof(LossyRecord) == 32);
static_assert(offsetof(LossyRecord, metres_per_unit) == 16);

// spec 5.3.3: frames per segment, the unit of decoding.
inline constexpr uint32_t kLossySegmentFrames = 16;
// spec 5.3.2: bit rate codes 0 to kMaxLossyBits are bits per component;
// kLossyRawCode stores the source's binary32 values.
inline constexpr uint8_t kMaxLossyBits = 24;
inline constexpr uint8_t kLossyRawCode = 32;
inline constexpr bool ValidLossyCode(uint8_t code) {
  return code <= kMaxLossyBits || code == kLossyRawCode;
}

// spec 5.3.4: per column of a fragment, 3 x (cmin, cext).
struct LossyClipRange {
  float min[3] = {0, 0, 0};
  float extent[3] = {0, 0, 0};
};
static_assert(sizeof(LossyClipRange) == 24);

// spec 5.3.4: one entry of a lossy fragment's segment table.
struct LossySegmentDesc {
  uint32_t offset = 0;  // relative to the fragment's first stored byte
  uint32_t length = 0;
  uint64_t checksum = 0;  // H(segment bytes, LossySegmentSeed(fragment seed, i))
};
static_assert(sizeof(LossySegmentDesc) == 16);

inline uint64_t LossySegmentSeed(uint64_t fragment_seed, uint32_t segment) {
  return Mix64(fragment_seed + 1 + segment);
}

}  // namespace mocapdb::file_format
