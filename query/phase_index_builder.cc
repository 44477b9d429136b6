#include "query/phase_index_builder.h"

#include <algorithm>
#include <cstring>
#include <numeric>

#include "format/phase_index_format.h"

namespace mocapdb {
namespace {

using namespace phase_format;  // NOLINT: the on-disk structs

// Names of one kind in sorted order, and each name's place in it by id.
struct RankedNames {
  std::vector<const std::string*> sorted;
  std::vector<uint32_t> rank;  // rank[id]
};
RankedNames Rank(const std::vector<const std::string*>& names) {
  std::vector<uint32_t> ids(names.size());
  std::iota(ids.begin(), ids.end(), 0u);
  std::sort(ids.begin(), ids.end(), [&](uint32_t a, uint32_t b) { return *names[a] < *names[b]; });
  RankedNames ranked;
  ranked.rank.resize(names.size());
  for (uint32_t r = 0; r < ids.size(); ++r) {
    ranked.sorted.push_back(names[ids[r]]);
    ranked.rank[ids[r]] = r;
  }
  return ranked;
}

// A phase with its key, channel and value given by rank.
struct RankedPhase {
  uint32_t key;
  uint32_t channel;
  uint32_t value;
  int64_t start_us;
  int64_t end_us;
};
// The order the intervals are stored in: by channel, value, key, then time.
bool StoredBefore(const RankedPhase& a, const RankedPhase& b) {
  if (a.channel != b.channel) return a.channel < b.channel;
  if (a.value != b.value) return a.value < b.value;
  if (a.key != b.key) return a.key < b.key;
  if (a.start_us != b.start_us) return a.start_us < b.start_us;
  return a.end_us < b.end_us;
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

// The index's tables (spec/phase-index.md), before they are laid out.
struct Tables {
  StringTable strings;
  std::vector<ChannelEntry> channels;
  std::vector<LabelEntry> labels;
  std::vector<GroupEntry> groups;
  std::vector<IntervalEntry> intervals;
  std::vector<ValueNameEntry> value_names;
  std::vector<uint32_t> value_labels;
  std::vector<MotionEntry> motions;
};

// The channel, label, group and interval tables of the sorted phases: a new
// channel, label (channel and value) or group (label and motion) wherever the
// sorted run changes. Returns the labels of each value rank.
std::vector<std::vector<uint32_t>> AddPhaseTables(const std::vector<RankedPhase>& phases,
                                                  const RankedNames& channel_names,
                                                  const RankedNames& value_names, Tables* t) {
  std::vector<std::vector<uint32_t>> labels_of_value(value_names.sorted.size());
  t->intervals.reserve(phases.size());
  for (size_t i = 0; i < phases.size(); ++i) {
    const RankedPhase& p = phases[i];
    const bool new_channel = i == 0 || p.channel != phases[i - 1].channel;
    const bool new_label = new_channel || p.value != phases[i - 1].value;
    const bool new_group = new_label || p.key != phases[i - 1].key;
    if (new_channel) {
      const std::string& name = *channel_names.sorted[p.channel];
      t->channels.push_back({t->strings.Offset(name), static_cast<uint32_t>(name.size()),
                             static_cast<uint32_t>(t->labels.size()), 0});
    }
    if (new_label) {
      const std::string& value = *value_names.sorted[p.value];
      labels_of_value[p.value].push_back(static_cast<uint32_t>(t->labels.size()));
      t->labels.push_back({t->strings.Offset(value), static_cast<uint32_t>(value.size()),
                           static_cast<uint32_t>(t->channels.size() - 1), p.value,
                           static_cast<uint32_t>(t->groups.size()), 0, 0});
      ++t->channels.back().label_count;
    }
    if (new_group) {
      t->groups.push_back({p.key, 0, t->intervals.size()});
      ++t->labels.back().group_count;
    }
    t->intervals.push_back({p.start_us, p.end_us});
    ++t->groups.back().interval_count;
    ++t->labels.back().phase_count;
  }
  return labels_of_value;
}

// The value names with their labels, and the motion keys, in sorted order.
void AddNameTables(const RankedNames& key_names, const RankedNames& value_names,
                   const std::vector<std::vector<uint32_t>>& labels_of_value, Tables* t) {
  for (uint32_t v = 0; v < labels_of_value.size(); ++v) {
    const std::string& name = *value_names.sorted[v];
    t->value_names.push_back({t->strings.Offset(name), static_cast<uint32_t>(name.size()),
                              static_cast<uint32_t>(t->value_labels.size()),
                              static_cast<uint32_t>(labels_of_value[v].size())});
    t->value_labels.insert(t->value_labels.end(), labels_of_value[v].begin(),
                           labels_of_value[v].end());
  }
  for (const std::string* key : key_names.sorted) {
    t->motions.push_back({t->strings.Offset(*key), static_cast<uint32_t>(key->size())});
  }
}

// The header, then each table at the next multiple of 8 bytes.
std::vector<std::byte> LayOut(const Tables& t) {
  Header header{};
  std::memcpy(header.magic, kMagic, sizeof(kMagic));
  header.version = static_cast<uint32_t>(Version::kLatest);
  header.header_size = sizeof(Header);
  header.channel_count = static_cast<uint32_t>(t.channels.size());
  header.label_count = static_cast<uint32_t>(t.labels.size());
  header.value_name_count = static_cast<uint32_t>(t.value_names.size());
  header.motion_count = static_cast<uint32_t>(t.motions.size());
  header.group_count = t.groups.size();
  header.interval_count = t.intervals.size();
  uint64_t end = sizeof(Header);
  auto place = [&end](uint64_t bytes) {
    const uint64_t offset = Align8(end);
    end = offset + bytes;
    return offset;
  };
  header.strings_offset = place(t.strings.bytes().size());
  header.strings_size = t.strings.bytes().size();
  header.channels_offset = place(t.channels.size() * sizeof(ChannelEntry));
  header.labels_offset = place(t.labels.size() * sizeof(LabelEntry));
  header.value_names_offset = place(t.value_names.size() * sizeof(ValueNameEntry));
  header.value_labels_offset = place(t.value_labels.size() * sizeof(uint32_t));
  header.motions_offset = place(t.motions.size() * sizeof(MotionEntry));
  header.groups_offset = place(t.groups.size() * sizeof(GroupEntry));
  header.intervals_offset = place(t.intervals.size() * sizeof(IntervalEntry));
  header.total_size = end;

  std::vector<std::byte> out(end);
  std::memcpy(out.data() + header.strings_offset, t.strings.bytes().data(),
              t.strings.bytes().size());
  Put(&out, header.channels_offset, t.channels);
  Put(&out, header.labels_offset, t.labels);
  Put(&out, header.value_names_offset, t.value_names);
  Put(&out, header.value_labels_offset, t.value_labels);
  Put(&out, header.motions_offset, t.motions);
  Put(&out, header.groups_offset, t.groups);
  Put(&out, header.intervals_offset, t.intervals);
  std::memcpy(out.data(), &header, sizeof(header));
  return out;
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
  const RankedNames keys = Rank(keys_.names);
  const RankedNames channels = Rank(channels_.names);
  const RankedNames values = Rank(values_.names);
  std::vector<RankedPhase> phases;
  phases.reserve(phases_.size());
  for (const Phase& p : phases_) {
    phases.push_back(
        {keys.rank[p.key], channels.rank[p.channel], values.rank[p.value], p.start_us, p.end_us});
  }
  std::sort(phases.begin(), phases.end(), StoredBefore);
  Tables tables;
  const std::vector<std::vector<uint32_t>> labels_of_value =
      AddPhaseTables(phases, channels, values, &tables);
  AddNameTables(keys, values, labels_of_value, &tables);
  return LayOut(tables);
}

}  // namespace mocapdb
