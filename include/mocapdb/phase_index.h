// PhaseIndex: the compiled phase index of a Database (spec/phase-index.md),
// read straight from the mapped section "phase-index", never copied.
//
// The index is a dictionary of channels (ELAN tiers, ANVIL tracks) and their
// values, and for each (channel, value) pair, a "label", the sorted intervals
// of its phases grouped per motion. Motions are numbered by their key in
// bytewise order, so motion ids sort like keys. Times are int64 microseconds.
//
// Open() checks the header, the checksum and every offset, count and string
// reference once; after that every accessor is a bounds-checked-once memcpy
// load and never fails. A PhaseIndex is a small copyable view: it borrows the
// bytes (from the Database's map or the caller's buffer), which must outlive
// it. All methods are const and safe to call from any number of threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string_view>

#include "mocapdb/status.h"

namespace mocapdb {

class Database;

// The name of the Database section holding the index.
inline constexpr std::string_view kPhaseIndexSection = "phase-index";

// The raw-data timing of one motion, used to turn milliseconds into frames
// (spec/phase-index.md, "From milliseconds to frames").
struct MotionTiming {
  double frame_time = 0.0;  // seconds per frame; 0 means no frames
  uint32_t frame_count = 0;
  // The Database has raw data for the key but cannot read it (its entry or
  // a directory slot on the way is damaged): frames are unknown, and that is
  // damage, never "no raw data".
  bool damaged = false;
};

// Returns the timing of the motion stored under a key, or nullopt when the
// Database has no raw data for it (a key that is not stored); a damaged one
// is a MotionTiming with `damaged` set. Called at most once per motion per query.
using TimingSource = std::function<std::optional<MotionTiming>(std::string_view key)>;

// One phase interval, [start_us, end_us]; start_us <= end_us.
struct PhaseInterval {
  int64_t start_us = 0;
  int64_t end_us = 0;
};

class PhaseIndex {
 public:
  // An empty index: no channels, no motions.
  PhaseIndex() = default;

  // The index stored in `db` (section "phase-index"); an empty index when the
  // section is absent. Frames are derived from db.Find(key) in the same
  // committed state. The index (and every copy) holds that state, so its
  // bytes stay mapped across Refresh, Commit and Compact; it is valid while
  // `db` is open.
  static Result<PhaseIndex> Open(const Database& db);

  // The index encoded in `bytes` (any alignment), validated as by Open().
  // `timing` may be empty: no hit will then carry frames.
  static Result<PhaseIndex> FromBytes(std::span<const std::byte> bytes, TimingSource timing = {});

  bool empty() const { return motion_count_ == 0; }
  std::span<const std::byte> bytes() const { return bytes_; }

  // --- Dictionary -----------------------------------------------------------
  uint32_t channel_count() const { return channel_count_; }
  std::string_view ChannelName(uint32_t channel) const;
  std::optional<uint32_t> FindChannel(std::string_view name) const;  // binary search

  uint32_t label_count() const { return label_count_; }
  // The labels of a channel are the ids [first, first + count), sorted by value.
  struct LabelRange {
    uint32_t first = 0;
    uint32_t count = 0;
  };
  LabelRange ChannelLabels(uint32_t channel) const;
  uint32_t LabelChannel(uint32_t label) const;
  std::string_view LabelValue(uint32_t label) const;
  uint64_t LabelPhaseCount(uint32_t label) const;  // over every motion
  std::optional<uint32_t> FindLabel(uint32_t channel, std::string_view value) const;

  // Distinct value names over all channels, sorted, with the labels carrying each.
  uint32_t value_name_count() const { return value_name_count_; }
  std::string_view ValueName(uint32_t value_name) const;
  std::optional<uint32_t> FindValueName(std::string_view value) const;
  // The labels whose value is ValueName(value_name), in label order.
  uint32_t ValueNameLabelCount(uint32_t value_name) const;
  uint32_t ValueNameLabel(uint32_t value_name, uint32_t i) const;

  // --- Motions --------------------------------------------------------------
  uint32_t motion_count() const { return motion_count_; }
  std::string_view MotionKey(uint32_t motion) const;
  std::optional<uint32_t> FindMotion(std::string_view key) const;
  // The timing of a motion's raw data, through the TimingSource.
  std::optional<MotionTiming> Timing(uint32_t motion) const;

  // --- Postings -------------------------------------------------------------
  // A label's phases are grouped per motion; groups are sorted by motion id.
  uint32_t GroupCount(uint32_t label) const;
  uint32_t GroupMotion(uint32_t label, uint32_t group) const;
  // The first group of `label` whose motion id is >= motion (GroupCount if none).
  uint32_t LowerBoundGroup(uint32_t label, uint32_t motion, uint32_t from_group = 0) const;
  // The phases of one group, sorted by (start_us, end_us); global interval ids
  // [first, first + count).
  struct IntervalRange {
    uint64_t first = 0;
    uint32_t count = 0;
  };
  IntervalRange GroupIntervals(uint32_t label, uint32_t group) const;
  PhaseInterval Interval(uint64_t interval) const;
  uint64_t interval_count() const { return interval_count_; }

 private:
  friend struct PhaseIndexDecoder;

  std::span<const std::byte> bytes_;
  TimingSource timing_;
  uint32_t channel_count_ = 0;
  uint32_t label_count_ = 0;
  uint32_t value_name_count_ = 0;
  uint32_t motion_count_ = 0;
  uint64_t group_count_ = 0;
  uint64_t interval_count_ = 0;
  uint64_t value_label_count_ = 0;
  const std::byte* strings_ = nullptr;
  uint64_t strings_size_ = 0;
  const std::byte* channels_ = nullptr;
  const std::byte* labels_ = nullptr;
  const std::byte* value_names_ = nullptr;
  const std::byte* value_labels_ = nullptr;
  const std::byte* motions_ = nullptr;
  const std::byte* groups_ = nullptr;
  const std::byte* intervals_ = nullptr;
};

}  // namespace mocapdb
