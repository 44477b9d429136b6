#include "engine/directory.h"

#include <bit>
#include <cstring>

namespace mocapdb::internal {
namespace ff = file_format;

uint64_t DirectoryCapacity(uint64_t motion_count) {
  if (motion_count == 0) return 0;
  uint64_t wanted = 2 * motion_count;
  if (wanted < ff::kMinDirectoryCapacity) wanted = ff::kMinDirectoryCapacity;
  return std::bit_ceil(wanted);
}

std::vector<ff::DirectorySlot> BuildDirectory(std::span<const DirectoryItem> items) {
  uint64_t capacity = DirectoryCapacity(items.size());
  std::vector<ff::DirectorySlot> slots(capacity);
  uint64_t mask = capacity - 1;
  for (const DirectoryItem& item : items) {
    uint64_t index = item.key_hash & mask;
    while (slots[index].entry_plus_one != 0) index = (index + 1) & mask;
    uint32_t plus_one = item.entry_index + 1;
    slots[index] =
        ff::DirectorySlot{item.key_hash, plus_one, ff::SlotCheck(item.key_hash, plus_one, index)};
  }
  return slots;
}

bool DirectoryProbe::Next(uint32_t* entry_index) {
  while (visited_ < capacity_) {
    uint64_t index = index_;
    index_ = (index_ + 1) & mask_;
    ++visited_;
    ff::DirectorySlot slot;
    std::memcpy(&slot, slots_ + index * sizeof(ff::DirectorySlot), sizeof(slot));
    if (slot.entry_plus_one == 0 && slot.key_hash == 0 && slot.check == 0) return false;
    if (slot.entry_plus_one == 0 ||
        slot.check != ff::SlotCheck(slot.key_hash, slot.entry_plus_one, index)) {
      if (damaged_++ == 0) first_damaged_ = index;
      continue;
    }
    if (slot.key_hash == key_hash_) {
      *entry_index = slot.entry_plus_one - 1;
      return true;
    }
  }
  return false;
}

}  // namespace mocapdb::internal
