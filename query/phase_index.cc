#include "mocapdb/phase_index.h"

#include <algorithm>
#include <cstring>

#include "format/phase_index_format.h"

namespace mocapdb {

using phase_format::ChannelEntry;
using phase_format::GroupEntry;
using phase_format::IntervalEntry;
using phase_format::LabelEntry;
using phase_format::LoadEntry;
using phase_format::LoadU32;
using phase_format::MotionEntry;
using phase_format::ValueNameEntry;

std::string_view PhaseIndex::ChannelName(uint32_t channel) const {
  const auto entry = LoadEntry<ChannelEntry>(channels_, channel);
  return {reinterpret_cast<const char*>(strings_) + entry.name_offset, entry.name_length};
}

std::optional<uint32_t> PhaseIndex::FindChannel(std::string_view name) const {
  uint32_t lo = 0, hi = channel_count_;
  while (lo < hi) {
    const uint32_t mid = lo + (hi - lo) / 2;
    if (ChannelName(mid) < name)
      lo = mid + 1;
    else
      hi = mid;
  }
  if (lo < channel_count_ && ChannelName(lo) == name) return lo;
  return std::nullopt;
}

PhaseIndex::LabelRange PhaseIndex::ChannelLabels(uint32_t channel) const {
  const auto entry = LoadEntry<ChannelEntry>(channels_, channel);
  return {entry.first_label, entry.label_count};
}

uint32_t PhaseIndex::LabelChannel(uint32_t label) const {
  return LoadEntry<LabelEntry>(labels_, label).channel;
}

std::string_view PhaseIndex::LabelValue(uint32_t label) const {
  const auto entry = LoadEntry<LabelEntry>(labels_, label);
  return {reinterpret_cast<const char*>(strings_) + entry.value_offset, entry.value_length};
}

uint64_t PhaseIndex::LabelPhaseCount(uint32_t label) const {
  return LoadEntry<LabelEntry>(labels_, label).phase_count;
}

std::optional<uint32_t> PhaseIndex::FindLabel(uint32_t channel, std::string_view value) const {
  const LabelRange range = ChannelLabels(channel);
  uint32_t lo = range.first, hi = range.first + range.count;
  while (lo < hi) {
    const uint32_t mid = lo + (hi - lo) / 2;
    if (LabelValue(mid) < value)
      lo = mid + 1;
    else
      hi = mid;
  }
  if (lo < range.first + range.count && LabelValue(lo) == value) return lo;
  return std::nullopt;
}

std::string_view PhaseIndex::ValueName(uint32_t value_name) const {
  const auto entry = LoadEntry<ValueNameEntry>(value_names_, value_name);
  return {reinterpret_cast<const char*>(strings_) + entry.name_offset, entry.name_length};
}

std::optional<uint32_t> PhaseIndex::FindValueName(std::string_view value) const {
  uint32_t lo = 0, hi = value_name_count_;
  while (lo < hi) {
    const uint32_t mid = lo + (hi - lo) / 2;
    if (ValueName(mid) < value)
      lo = mid + 1;
    else
      hi = mid;
  }
  if (lo < value_name_count_ && ValueName(lo) == value) return lo;
  return std::nullopt;
}

uint32_t PhaseIndex::ValueNameLabelCount(uint32_t value_name) const {
  return LoadEntry<ValueNameEntry>(value_names_, value_name).count;
}

uint32_t PhaseIndex::ValueNameLabel(uint32_t value_name, uint32_t i) const {
  return LoadU32(value_labels_, LoadEntry<ValueNameEntry>(value_names_, value_name).first + i);
}

std::string_view PhaseIndex::MotionKey(uint32_t motion) const {
  const auto entry = LoadEntry<MotionEntry>(motions_, motion);
  return {reinterpret_cast<const char*>(strings_) + entry.key_offset, entry.key_length};
}

std::optional<uint32_t> PhaseIndex::FindMotion(std::string_view key) const {
  uint32_t lo = 0, hi = motion_count_;
  while (lo < hi) {
    const uint32_t mid = lo + (hi - lo) / 2;
    if (MotionKey(mid) < key)
      lo = mid + 1;
    else
      hi = mid;
  }
  if (lo < motion_count_ && MotionKey(lo) == key) return lo;
  return std::nullopt;
}

std::optional<MotionTiming> PhaseIndex::Timing(uint32_t motion) const {
  if (!timing_) return std::nullopt;
  return timing_(MotionKey(motion));
}

uint32_t PhaseIndex::GroupCount(uint32_t label) const {
  return LoadEntry<LabelEntry>(labels_, label).group_count;
}

uint32_t PhaseIndex::GroupMotion(uint32_t label, uint32_t group) const {
  const uint32_t first = LoadEntry<LabelEntry>(labels_, label).first_group;
  return LoadEntry<GroupEntry>(groups_, uint64_t{first} + group).motion;
}

uint32_t PhaseIndex::LowerBoundGroup(uint32_t label, uint32_t motion, uint32_t from_group) const {
  const auto entry = LoadEntry<LabelEntry>(labels_, label);
  // Galloping from `from_group`: a cursor stepping through motions in order
  // finds the next group in O(log distance), not O(log groups).
  uint32_t lo = from_group, step = 1, hi = from_group;
  while (hi < entry.group_count &&
         LoadEntry<GroupEntry>(groups_, uint64_t{entry.first_group} + hi).motion < motion) {
    lo = hi + 1;
    hi = hi + step > entry.group_count ? entry.group_count : hi + step;
    step *= 2;
  }
  while (lo < hi) {
    const uint32_t mid = lo + (hi - lo) / 2;
    if (LoadEntry<GroupEntry>(groups_, uint64_t{entry.first_group} + mid).motion < motion) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

PhaseIndex::IntervalRange PhaseIndex::GroupIntervals(uint32_t label, uint32_t group) const {
  const uint32_t first = LoadEntry<LabelEntry>(labels_, label).first_group;
  const auto entry = LoadEntry<GroupEntry>(groups_, uint64_t{first} + group);
  return {entry.first_interval, entry.interval_count};
}

PhaseInterval PhaseIndex::Interval(uint64_t interval) const {
  const auto entry = LoadEntry<IntervalEntry>(intervals_, interval);
  return {entry.start_us, entry.end_us};
}

}  // namespace mocapdb
