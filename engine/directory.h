// The motion directory (spec/format.md section 3.2): building the hash table
// at commit, and probing it in place. Internal to engine/.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "format/file_format.h"

namespace mocapdb::internal {

// The capacity for `motion_count` motions: a power of two >= 8 and >= 2 * count.
uint64_t DirectoryCapacity(uint64_t motion_count);

struct DirectoryItem {
  uint64_t key_hash;
  uint32_t entry_index;
};

// The slots for `items` (distinct keys) at DirectoryCapacity(items.size()).
std::vector<file_format::DirectorySlot> BuildDirectory(std::span<const DirectoryItem> items);

// One probe sequence over mapped slots: call Next() until it returns false.
// Damaged slots (their check fails) are skipped and counted.
class DirectoryProbe {
 public:
  // REQUIRES: capacity is a power of two; slots points at `capacity` slots.
  DirectoryProbe(const std::byte* slots, uint64_t capacity, uint64_t key_hash)
      : slots_(slots),
        mask_(capacity - 1),
        capacity_(capacity),
        key_hash_(key_hash),
        index_(key_hash & (capacity - 1)) {}

  // Advances to the next occupied slot whose key_hash matches; false at an
  // empty slot or after `capacity` slots. *entry_index is the candidate.
  bool Next(uint32_t* entry_index);
  uint64_t damaged_slots() const { return damaged_; }
  uint64_t first_damaged_slot() const { return first_damaged_; }

 private:
  const std::byte* slots_;
  uint64_t mask_;
  uint64_t capacity_;
  uint64_t key_hash_;
  uint64_t index_;
  uint64_t visited_ = 0;
  uint64_t damaged_ = 0;
  uint64_t first_damaged_ = 0;
};

}  // namespace mocapdb::internal
