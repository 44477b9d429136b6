// Internal: the on-disk structs of the phase index (spec/phase-index.md).
// Fixed-width little-endian fields; readers load them with memcpy (LoadEntry),
// never through a cast pointer, so the section may sit at any alignment.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace mocapdb::phase_format {

static_assert(std::endian::native == std::endian::little,
              "the phase index is little-endian; a big-endian reader must byte-swap");

inline constexpr char kMagic[8] = {'M', 'D', 'B', 'P', 'H', 'I', 'X', '\0'};

// The format versions; values are never reused.
enum class Version : uint32_t {
  kV1 = 1,  // the header's checksum field holds a CRC-32C of the section
  kV2 = 2,  // the checksum field is 0: the Database's checksum of the section is the only one
  kFirst = kV1,
  kLatest = kV2,
};

// spec/phase-index.md, "Header".
struct Header {
  char magic[8];
  uint32_t version;
  uint32_t header_size;
  uint64_t total_size;
  uint32_t channel_count;
  uint32_t label_count;
  uint32_t value_name_count;
  uint32_t motion_count;
  uint64_t group_count;
  uint64_t interval_count;
  uint64_t strings_offset;
  uint64_t strings_size;
  uint64_t channels_offset;
  uint64_t labels_offset;
  uint64_t value_names_offset;
  uint64_t value_labels_offset;
  uint64_t motions_offset;
  uint64_t groups_offset;
  uint64_t intervals_offset;
  uint32_t checksum;  // version 1: CRC-32C (spec/phase-index.md); version 2: 0
  uint32_t reserved;
};
static_assert(sizeof(Header) == 136);
inline constexpr size_t kChecksumOffset = offsetof(Header, checksum);
static_assert(kChecksumOffset == 128);

// spec/phase-index.md, "Tables".
struct ChannelEntry {
  uint32_t name_offset;
  uint32_t name_length;
  uint32_t first_label;
  uint32_t label_count;
};
static_assert(sizeof(ChannelEntry) == 16);

struct LabelEntry {
  uint32_t value_offset;
  uint32_t value_length;
  uint32_t channel;
  uint32_t value_name;
  uint32_t first_group;
  uint32_t group_count;
  uint64_t phase_count;
};
static_assert(sizeof(LabelEntry) == 32);

struct ValueNameEntry {
  uint32_t name_offset;
  uint32_t name_length;
  uint32_t first;
  uint32_t count;
};
static_assert(sizeof(ValueNameEntry) == 16);

struct MotionEntry {
  uint32_t key_offset;
  uint32_t key_length;
};
static_assert(sizeof(MotionEntry) == 8);

struct GroupEntry {
  uint32_t motion;
  uint32_t interval_count;
  uint64_t first_interval;
};
static_assert(sizeof(GroupEntry) == 16);

struct IntervalEntry {
  int64_t start_us;
  int64_t end_us;
};
static_assert(sizeof(IntervalEntry) == 16);

template <typename T>
T LoadEntry(const std::byte* table, uint64_t index) {
  T entry;
  std::memcpy(&entry, table + index * sizeof(T), sizeof(T));
  return entry;
}

inline uint32_t LoadU32(const std::byte* table, uint64_t index) {
  return LoadEntry<uint32_t>(table, index);
}

}  // namespace mocapdb::phase_format
