// The superblock (spec/format.md section 3.1): one of two slots at offsets 0
// and 4096 describing a committed generation. Included by file_format.h.
#pragma once

#include <cstddef>
#include <cstdint>

namespace mocapdb::file_format {

// Where a metadata table lies and how many elements it holds (spec 3.1).
struct TableRef {
  uint64_t offset = 0;
  uint64_t length = 0;  // bytes; count * element size
  uint64_t count = 0;
  uint64_t checksum = 0;  // H(table, kTable) for skeletons and sections; 0 otherwise
};
static_assert(sizeof(TableRef) == 32);

struct Superblock {
  uint8_t magic[8] = {};
  uint32_t format_version = 0;
  uint32_t superblock_size = 0;
  uint64_t generation = 0;
  uint64_t file_end = 0;
  uint64_t live_bytes = 0;
  uint64_t incompatible_features = 0;
  uint64_t compatible_features = 0;
  TableRef directory;
  TableRef entries;
  TableRef skeletons;
  TableRef sections;
  uint8_t reserved[64] = {};
  uint64_t checksum = 0;  // H(bytes [0, 248), kSuperblock)
};
static_assert(sizeof(Superblock) == 256);
static_assert(offsetof(Superblock, directory) == 56);
static_assert(offsetof(Superblock, entries) == 88);
static_assert(offsetof(Superblock, skeletons) == 120);
static_assert(offsetof(Superblock, sections) == 152);
static_assert(offsetof(Superblock, checksum) == 248);
inline constexpr size_t kSuperblockChecksummedBytes = offsetof(Superblock, checksum);

}  // namespace mocapdb::file_format
