// The skeleton and section tables (spec/format.md sections 3.9 and 3.10).
// Included by file_format.h.
#pragma once

#include <cstdint>

namespace mocapdb::file_format {

struct SkeletonDesc {
  uint64_t offset = 0;  // absolute, of the blob
  uint64_t length = 0;
  uint64_t checksum = 0;  // H(blob, kSkeleton)
  uint32_t joint_count = 0;
  uint32_t translated_count = 0;
};
static_assert(sizeof(SkeletonDesc) == 32);

// Sorted by name bytes in the table.
struct SectionDesc {
  uint64_t name_offset = 0;  // absolute
  uint32_t name_length = 0;
  uint32_t reserved = 0;
  uint64_t data_offset = 0;  // absolute, 64-aligned
  uint64_t data_length = 0;
  uint64_t data_checksum = 0;  // H(data, kSection)
  uint64_t name_hash = 0;      // H(name, kKey)
};
static_assert(sizeof(SectionDesc) == 48);

}  // namespace mocapdb::file_format
