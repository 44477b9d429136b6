// A PoseIndex's motions by key, for the many lookups of a search given
// segments (one per segment whose key differs from the previous one's): an
// open-addressing table of (hash, motion) pairs, a power of two of slots at
// most half full, probed linearly. A lookup hashes the key once, reads one
// or two adjacent slots and compares the key only where the whole 64-bit hash
// matches: no node to chase, as std::unordered_map's buckets have (35 ns a
// lookup for 27,000 scrambled segments, bench/REPORT.md). Internal to select/.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "format/checksum.h"

namespace mocapdb::internal {

class MotionKeyTable {
 public:
  // key_of(i) is motion i's key, a view the table keeps: what it views must
  // outlive the table unchanged. REQUIRES: keys unique.
  template <class KeyOf>
  void Build(size_t count, KeyOf key_of) {
    size_t slots = 16;
    while (slots < 2 * count) slots *= 2;
    mask_ = slots - 1;
    slots_.assign(slots, Slot{});
    keys_.clear();
    for (size_t i = 0; i < count; ++i) {
      keys_.push_back(key_of(i));
      const uint64_t hash = Hash(keys_.back());
      size_t at = hash & mask_;
      while (slots_[at].motion_plus_one != 0) at = (at + 1) & mask_;
      slots_[at] = {hash, static_cast<uint32_t>(i + 1)};
    }
  }

  // The motion of `key`, or -1.
  int64_t Find(std::string_view key) const {
    if (slots_.empty()) return -1;
    const uint64_t hash = Hash(key);
    for (size_t at = hash & mask_;; at = (at + 1) & mask_) {
      const Slot& slot = slots_[at];
      if (slot.motion_plus_one == 0) return -1;
      if (slot.hash == hash && keys_[slot.motion_plus_one - 1] == key) {
        return static_cast<int64_t>(slot.motion_plus_one) - 1;
      }
    }
  }

 private:
  struct Slot {
    uint64_t hash = 0;
    uint32_t motion_plus_one = 0;  // 0: empty
  };

  // The file format's key hash (spec/format.md 4), which the engine's
  // directory probes with too: keys of up to 64 bytes hash in registers.
  static uint64_t Hash(std::string_view key) {
    return Checksum64(key.data(), key.size(), ChecksumSeed::kKey);
  }

  size_t mask_ = 0;
  std::vector<Slot> slots_;
  std::vector<std::string_view> keys_;
};

}  // namespace mocapdb::internal
