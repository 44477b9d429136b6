#include "query/phase_index_builder.h"

#include <algorithm>
#include <cstring>
#include <numeric>

#include "format/phase_index_format.h"

namespace mocapdb {
namespace {

using namespace phase_format;  // NOLINT: the on-disk structs

// Positions of `names` in sorted order: rank[id].
std::vector<uint32_t> Ranks(const std::vector<const std::string*>& names,
                            std::vector<uint32_t>* sorted_ids) {
  sorted_ids->resize(names.size());
  std::iota(sorted_ids->begin(), sorted_ids->end(), 0u);
  std::sort(sorted_ids->begin(), sorted_ids->end(),
            [&](uint32_t a, uint32_t b) { return *names[a] < *names[b]; });
  std::vector<uint32_t> rank(names.size());
  for (uint32_t r = 0; r < sorted_ids->size(); ++r) rank[(*sorted_ids)[r]] = r;
  return rank;
}

// Appends strings once each and remembers where.
class StringTable {
 public:
  uint32_t Offset(const std::string& s) {
    auto [it, inserted] = offsets_.try_emplace(s, static_cast<uint32_t>(bytes_.size()));
    if (inserted) bytes_.insert(bytes_.end(), s.begin(), s.end());
    return it->second;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::unordered_map<std::string, uint32_t> offsets_;
  std::string bytes_;
};

uint64_t Align8(uint64_t n) { return (n + 7) & ~uint64_t{7}; }

template <typename T>
void Put(std::vector<std::byte>* out, uint64_t offset, const std::vector<T>& table) {
  if (!table.empty()) std::memcpy(out->data() + offset, table.data(), table.size() * sizeof(T));
}

}  // namespace

uint32_t PhaseIndexBuilder::Pool::Intern(std::string_view name) {
  auto [it, inserted] = ids.try_emplace(std::string(name), static_cast<uint32_t>(names.size()));
  if (inserted) names.push_back(&it->first);
  return it->second;
}

void PhaseIndexBuilder::Add(std::string_view key, std::string_view channel, std::string_view value,
                            int64_t start_us, int64_t end_us) {
  phases_.push_back(
      {keys_.Intern(key), channels_.Intern(channel), values_.Intern(value), start_us, end_us});
}

void PhaseIndexBuilder::AddIndex(const PhaseIndex& index,
                                 const std::set<std::string, std::less<>>& except_keys) {
  for (uint32_t label = 0; label < index.label_count(); ++label) {
    const std::string_view channel = index.ChannelName(index.LabelChannel(label));
    const std::string_view value = index.LabelValue(label);
    for (uint32_t g = 0; g < index.GroupCount(label); ++g) {
      const std::string_view key = index.MotionKey(index.GroupMotion(label, g));
      if (except_keys.contains(key)) continue;
      const PhaseIndex::IntervalRange range = index.GroupIntervals(label, g);
      for (uint64_t i = range.first; i < range.first + range.count; ++i) {
        const PhaseInterval interval = index.Interval(i);
        Add(key, channel, value, interval.start_us, interval.end_us);
      }
    }
  }
}

std::vector<std::byte> PhaseIndexBuilder::Build() const {
  std::vector<uint32_t> sorted_keys, sorted_channels, sorted_values;
  const std::vector<uint32_t> key_rank = Ranks(keys_.names, &sorted_keys);
  const std::vector<uint32_t> channel_rank = Ranks(channels_.names, &sorted_channels);
  const std::vector<uint32_t> value_rank = Ranks(values_.names, &sorted_values);

  std::vector<Phase> phases = phases_;
  for (Phase& p : phases) {
    p.key = key_rank[p.key];
    p.channel = channel_rank[p.channel];
    p.value = value_rank[p.value];
  }
  std::sort(phases.begin(), phases.end(), [](const Phase& a, const Phase& b) {
    if (a.channel != b.channel) return a.channel < b.channel;
    if (a.value != b.value) return a.value < b.value;
    if (a.key != b.key) return a.key < b.key;
    if (a.start_us != b.start_us) return a.start_us < b.start_us;
    return a.end_us < b.end_us;
  });

  StringTable strings;
  std::vector<ChannelEntry> channels;
  std::vector<LabelEntry> labels;
  std::vector<GroupEntry> groups;
  std::vector<IntervalEntry> intervals;
  intervals.reserve(phases.size());
  std::vector<std::vector<uint32_t>> labels_of_value(values_.names.size());
  for (size_t i = 0; i < phases.size(); ++i) {
    const Phase& p = phases[i];
    const bool new_channel = i == 0 || p.channel != phases[i - 1].channel;
    const bool new_label = new_channel || p.value != phases[i - 1].value;
    const bool new_group = new_label || p.key != phases[i - 1].key;
    if (new_channel) {
      const std::string& name = *channels_.names[sorted_channels[p.channel]];
      channels.push_back({strings.Offset(name), static_cast<uint32_t>(name.size()),
                          static_cast<uint32_t>(labels.size()), 0});
    }
    if (new_label) {
      const std::string& value = *values_.names[sorted_values[p.value]];
      labels_of_value[p.value].push_back(static_cast<uint32_t>(labels.size()));
      labels.push_back({strings.Offset(value), static_cast<uint32_t>(value.size()),
                        static_cast<uint32_t>(channels.size() - 1), p.value,
                        static_cast<uint32_t>(groups.size()), 0, 0});
      ++channels.back().label_count;
    }
    if (new_group) {
      groups.push_back({p.key, 0, intervals.size()});
      ++labels.back().group_count;
    }
    intervals.push_back({p.start_us, p.end_us});
    ++groups.back().interval_count;
    ++labels.back().phase_count;
  }

  std::vector<ValueNameEntry> value_names;
  std::vector<uint32_t> value_labels;
  for (uint32_t v = 0; v < labels_of_value.size(); ++v) {
    const std::string& name = *values_.names[sorted_values[v]];
    value_names.push_back({strings.Offset(name), static_cast<uint32_t>(name.size()),
                           static_cast<uint32_t>(value_labels.size()),
                           static_cast<uint32_t>(labels_of_value[v].size())});
    value_labels.insert(value_labels.end(), labels_of_value[v].begin(), labels_of_value[v].end());
  }
  std::vector<MotionEntry> motions;
  for (uint32_t id : sorted_keys) {
    const std::string& key = *keys_.names[id];
    motions.push_back({strings.Offset(key), static_cast<uint32_t>(key.size())});
  }

  Header header{};
  std::memcpy(header.magic, kMagic, sizeof(kMagic));
  header.version = static_cast<uint32_t>(Version::kLatest);
  header.header_size = sizeof(Header);
  header.channel_count = static_cast<uint32_t>(channels.size());
  header.label_count = static_cast<uint32_t>(labels.size());
  header.value_name_count = static_cast<uint32_t>(value_names.size());
  header.motion_count = static_cast<uint32_t>(motions.size());
  header.group_count = groups.size();
  header.interval_count = intervals.size();
  uint64_t end = sizeof(Header);
  auto place = [&end](uint64_t bytes) {
    const uint64_t offset = Align8(end);
    end = offset + bytes;
    return offset;
  };
  header.strings_offset = place(strings.bytes().size());
  header.strings_size = strings.bytes().size();
  header.channels_offset = place(channels.size() * sizeof(ChannelEntry));
  header.labels_offset = place(labels.size() * sizeof(LabelEntry));
  header.value_names_offset = place(value_names.size() * sizeof(ValueNameEntry));
  header.value_labels_offset = place(value_labels.size() * sizeof(uint32_t));
  header.motions_offset = place(motions.size() * sizeof(MotionEntry));
  header.groups_offset = place(groups.size() * sizeof(GroupEntry));
  header.intervals_offset = place(intervals.size() * sizeof(IntervalEntry));
  header.total_size = end;

  std::vector<std::byte> out(end);
  std::memcpy(out.data() + header.strings_offset, strings.bytes().data(), strings.bytes().size());
  Put(&out, header.channels_offset, channels);
  Put(&out, header.labels_offset, labels);
  Put(&out, header.value_names_offset, value_names);
  Put(&out, header.value_labels_offset, value_labels);
  Put(&out, header.motions_offset, motions);
  Put(&out, header.groups_offset, groups);
  Put(&out, header.intervals_offset, intervals);
  std::memcpy(out.data(), &header, sizeof(header));
  return out;
}

}  // namespace mocapdb
