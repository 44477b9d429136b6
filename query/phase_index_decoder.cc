// Opening a phase index: the checks of spec/phase-index.md, "Invariants",
// done once so that no accessor needs to check anything.
#include <cstring>
#include <string>

#include "format/phase_index_format.h"
#include "mocapdb/phase_index.h"
#include "query/crc32c.h"

namespace mocapdb {

using phase_format::ChannelEntry;
using phase_format::GroupEntry;
using phase_format::Header;
using phase_format::IntervalEntry;
using phase_format::LabelEntry;
using phase_format::LoadEntry;
using phase_format::LoadU32;
using phase_format::MotionEntry;
using phase_format::ValueNameEntry;

// Checks every invariant of spec/phase-index.md and fills the PhaseIndex.
struct PhaseIndexDecoder {
  std::span<const std::byte> bytes;
  PhaseIndex* out;

  static Status Bad(const std::string& what) { return Status::Corruption("phase-index: " + what); }

  Status Decode();
  Status Table(const char* name, uint64_t offset, uint64_t count, uint64_t entry_size,
               uint64_t* previous_end, const std::byte** table) const;
  Status CheckString(uint32_t offset, uint32_t length, const std::string& what) const {
    if (uint64_t{offset} + length > out->strings_size_) return Bad(what + ": string past end");
    return Status::Ok();
  }
  Status CheckChannels() const;
  Status CheckLabels() const;
  Status CheckValueNames() const;
  Status CheckMotions() const;
  Status CheckGroupsAndIntervals() const;
};

Status PhaseIndexDecoder::Table(const char* name, uint64_t offset, uint64_t count,
                                uint64_t entry_size, uint64_t* previous_end,
                                const std::byte** table) const {
  if (offset % 8 != 0 || offset < *previous_end || offset > bytes.size()) {
    return Bad(std::string(name) + " table: bad offset " + std::to_string(offset));
  }
  if (count > (bytes.size() - offset) / entry_size) {
    return Bad(std::string(name) + " table: " + std::to_string(count) + " entries past end");
  }
  *previous_end = offset + count * entry_size;
  *table = bytes.data() + offset;
  return Status::Ok();
}

Status PhaseIndexDecoder::Decode() {
  if (bytes.size() < sizeof(Header)) return Bad("shorter than its header");
  Header header;
  std::memcpy(&header, bytes.data(), sizeof(header));
  if (std::memcmp(header.magic, phase_format::kMagic, sizeof(header.magic)) != 0) {
    return Bad("bad magic");
  }
  if (header.version < static_cast<uint32_t>(phase_format::Version::kFirst) ||
      header.version > static_cast<uint32_t>(phase_format::Version::kLatest)) {
    return Status::NotSupported("phase-index: format version " + std::to_string(header.version) +
                                " is not supported");
  }
  if (header.header_size != sizeof(Header) || header.reserved != 0) return Bad("bad header");
  if (header.total_size != bytes.size()) {
    return Bad("size " + std::to_string(bytes.size()) + " but header says " +
               std::to_string(header.total_size));
  }
  // Version 1 carried a CRC-32C of its own; from version 2 on the Database's
  // checksum of the section is the one check of these bytes and the field is 0.
  if (header.version == static_cast<uint32_t>(phase_format::Version::kV1)) {
    const uint32_t zero = 0;
    uint32_t crc = Crc32c(bytes.first(phase_format::kChecksumOffset));
    crc = Crc32c(std::as_bytes(std::span(&zero, 1)), crc);
    crc = Crc32c(bytes.subspan(phase_format::kChecksumOffset + sizeof(zero)), crc);
    if (crc != header.checksum) return Bad("checksum mismatch");
  } else if (header.checksum != 0) {
    return Bad("bad header");
  }
  if (header.group_count > UINT32_MAX || header.strings_size > UINT32_MAX) {
    return Bad("count out of range");
  }

  PhaseIndex& index = *out;
  uint64_t end = sizeof(Header);
  MOCAPDB_RETURN_IF_ERROR(
      Table("string", header.strings_offset, header.strings_size, 1, &end, &index.strings_));
  index.strings_size_ = header.strings_size;
  MOCAPDB_RETURN_IF_ERROR(Table("channel", header.channels_offset, header.channel_count,
                                sizeof(ChannelEntry), &end, &index.channels_));
  MOCAPDB_RETURN_IF_ERROR(Table("label", header.labels_offset, header.label_count,
                                sizeof(LabelEntry), &end, &index.labels_));
  MOCAPDB_RETURN_IF_ERROR(Table("value name", header.value_names_offset, header.value_name_count,
                                sizeof(ValueNameEntry), &end, &index.value_names_));
  MOCAPDB_RETURN_IF_ERROR(Table("value label", header.value_labels_offset, header.label_count,
                                sizeof(uint32_t), &end, &index.value_labels_));
  MOCAPDB_RETURN_IF_ERROR(Table("motion", header.motions_offset, header.motion_count,
                                sizeof(MotionEntry), &end, &index.motions_));
  MOCAPDB_RETURN_IF_ERROR(Table("group", header.groups_offset, header.group_count,
                                sizeof(GroupEntry), &end, &index.groups_));
  MOCAPDB_RETURN_IF_ERROR(Table("interval", header.intervals_offset, header.interval_count,
                                sizeof(IntervalEntry), &end, &index.intervals_));
  index.channel_count_ = header.channel_count;
  index.label_count_ = header.label_count;
  index.value_name_count_ = header.value_name_count;
  index.motion_count_ = header.motion_count;
  index.group_count_ = header.group_count;
  index.interval_count_ = header.interval_count;

  MOCAPDB_RETURN_IF_ERROR(CheckChannels());
  MOCAPDB_RETURN_IF_ERROR(CheckLabels());
  MOCAPDB_RETURN_IF_ERROR(CheckValueNames());
  MOCAPDB_RETURN_IF_ERROR(CheckMotions());
  return CheckGroupsAndIntervals();
}

Status PhaseIndexDecoder::CheckChannels() const {
  const PhaseIndex& index = *out;
  uint64_t next_label = 0;
  for (uint32_t c = 0; c < index.channel_count_; ++c) {
    const auto entry = LoadEntry<ChannelEntry>(index.channels_, c);
    const std::string what = "channel " + std::to_string(c);
    MOCAPDB_RETURN_IF_ERROR(CheckString(entry.name_offset, entry.name_length, what));
    if (c > 0 && !(index.ChannelName(c - 1) < index.ChannelName(c))) {
      return Bad(what + ": names not strictly increasing");
    }
    if (entry.first_label != next_label || entry.label_count == 0) {
      return Bad(what + ": bad label range");
    }
    next_label += entry.label_count;
  }
  if (next_label != index.label_count_) return Bad("channels do not cover the labels");
  return Status::Ok();
}

Status PhaseIndexDecoder::CheckLabels() const {
  const PhaseIndex& index = *out;
  uint64_t next_group = 0;
  for (uint32_t c = 0; c < index.channel_count_; ++c) {
    const PhaseIndex::LabelRange range = index.ChannelLabels(c);
    for (uint32_t l = range.first; l < range.first + range.count; ++l) {
      const auto entry = LoadEntry<LabelEntry>(index.labels_, l);
      const std::string what = "label " + std::to_string(l);
      MOCAPDB_RETURN_IF_ERROR(CheckString(entry.value_offset, entry.value_length, what));
      if (entry.channel != c) return Bad(what + ": wrong channel");
      if (l > range.first && !(index.LabelValue(l - 1) < index.LabelValue(l))) {
        return Bad(what + ": values not strictly increasing");
      }
      if (entry.value_name >= index.value_name_count_) return Bad(what + ": bad value name");
      const auto name = LoadEntry<ValueNameEntry>(index.value_names_, entry.value_name);
      MOCAPDB_RETURN_IF_ERROR(CheckString(name.name_offset, name.name_length, what));
      if (index.ValueName(entry.value_name) != index.LabelValue(l)) {
        return Bad(what + ": value name differs from value");
      }
      if (entry.first_group != next_group || entry.group_count == 0) {
        return Bad(what + ": bad group range");
      }
      next_group += entry.group_count;
    }
  }
  if (next_group != index.group_count_) return Bad("labels do not cover the groups");
  return Status::Ok();
}

Status PhaseIndexDecoder::CheckValueNames() const {
  const PhaseIndex& index = *out;
  uint64_t next = 0;
  for (uint32_t v = 0; v < index.value_name_count_; ++v) {
    const auto entry = LoadEntry<ValueNameEntry>(index.value_names_, v);
    const std::string what = "value name " + std::to_string(v);
    MOCAPDB_RETURN_IF_ERROR(CheckString(entry.name_offset, entry.name_length, what));
    if (v > 0 && !(index.ValueName(v - 1) < index.ValueName(v))) {
      return Bad(what + ": names not strictly increasing");
    }
    if (entry.first != next || entry.count == 0 || entry.count > index.label_count_ - next) {
      return Bad(what + ": bad label range");
    }
    for (uint32_t i = 0; i < entry.count; ++i) {
      const uint32_t label = LoadU32(index.value_labels_, entry.first + i);
      if (label >= index.label_count_ ||
          LoadEntry<LabelEntry>(index.labels_, label).value_name != v ||
          (i > 0 && label <= LoadU32(index.value_labels_, entry.first + i - 1))) {
        return Bad(what + ": bad label list");
      }
    }
    next += entry.count;
  }
  if (next != index.label_count_) return Bad("value names do not cover the labels");
  return Status::Ok();
}

Status PhaseIndexDecoder::CheckMotions() const {
  const PhaseIndex& index = *out;
  for (uint32_t m = 0; m < index.motion_count_; ++m) {
    const auto entry = LoadEntry<MotionEntry>(index.motions_, m);
    const std::string what = "motion " + std::to_string(m);
    MOCAPDB_RETURN_IF_ERROR(CheckString(entry.key_offset, entry.key_length, what));
    if (entry.key_length == 0) return Bad(what + ": empty key");
    if (m > 0 && !(index.MotionKey(m - 1) < index.MotionKey(m))) {
      return Bad(what + ": keys not strictly increasing");
    }
  }
  return Status::Ok();
}

Status PhaseIndexDecoder::CheckGroupsAndIntervals() const {
  const PhaseIndex& index = *out;
  uint64_t next_interval = 0;
  for (uint32_t l = 0; l < index.label_count_; ++l) {
    const auto label = LoadEntry<LabelEntry>(index.labels_, l);
    uint64_t phases = 0;
    for (uint32_t g = 0; g < label.group_count; ++g) {
      const auto group = LoadEntry<GroupEntry>(index.groups_, uint64_t{label.first_group} + g);
      const std::string what = "label " + std::to_string(l) + " group " + std::to_string(g);
      if (group.motion >= index.motion_count_) return Bad(what + ": bad motion");
      if (g > 0 && group.motion <= index.GroupMotion(l, g - 1)) {
        return Bad(what + ": motions not strictly increasing");
      }
      if (group.first_interval != next_interval || group.interval_count == 0 ||
          group.interval_count > index.interval_count_ - next_interval) {
        return Bad(what + ": bad interval range");
      }
      IntervalEntry previous{INT64_MIN, INT64_MIN};
      for (uint32_t i = 0; i < group.interval_count; ++i) {
        const auto interval = LoadEntry<IntervalEntry>(index.intervals_, next_interval + i);
        if (interval.start_us > interval.end_us || interval.start_us < previous.start_us ||
            (interval.start_us == previous.start_us && interval.end_us < previous.end_us)) {
          return Bad(what + ": intervals not sorted or reversed");
        }
        previous = interval;
      }
      next_interval += group.interval_count;
      phases += group.interval_count;
    }
    if (phases != label.phase_count) return Bad("label " + std::to_string(l) + ": bad phase count");
  }
  if (next_interval != index.interval_count_) return Bad("groups do not cover the intervals");
  return Status::Ok();
}

Result<PhaseIndex> PhaseIndex::FromBytes(std::span<const std::byte> bytes, TimingSource timing) {
  PhaseIndex index;
  index.bytes_ = bytes;
  index.timing_ = std::move(timing);
  PhaseIndexDecoder decoder{bytes, &index};
  MOCAPDB_RETURN_IF_ERROR(decoder.Decode());
  return index;
}

}  // namespace mocapdb
