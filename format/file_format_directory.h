// A slot of the motion directory, the open-addressing hash table probed
// straight from the map (spec/format.md section 3.2). Included by
// file_format.h.
#pragma once

#include <cstdint>

#include "format/checksum.h"

namespace mocapdb::file_format {

struct DirectorySlot {
  uint64_t key_hash = 0;        // H(key, kKey)
  uint32_t entry_plus_one = 0;  // 0: empty
  uint32_t check = 0;           // SlotCheck(...)
};
static_assert(sizeof(DirectorySlot) == 16);

// The self-check of an occupied slot: it binds the slot's contents to its position.
inline uint32_t SlotCheck(uint64_t key_hash, uint32_t entry_plus_one, uint64_t slot_index) {
  return static_cast<uint32_t>(
      Mix64(key_hash ^ (uint64_t{entry_plus_one} * 0x9E3779B97F4A7C15ull) ^ slot_index));
}

}  // namespace mocapdb::file_format
