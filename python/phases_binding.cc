// Database.channels() and Database.phases(key): the phase index as `mocapdb
// phases` shows it, and one motion's phases, for Python.
#include <pybind11/stl.h>

#include <algorithm>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "mocapdb/phase_index.h"
#include "python/binding.h"

namespace mocapdb::python {
namespace {

// {channel: {value: phase count}} over every motion, sorted bytewise (as `mocapdb phases DB`).
std::map<std::string, std::map<std::string, uint64_t>> Channels(const py::object& database) {
  DatabaseHandle handle = HandleOf(database);
  py::gil_scoped_release release;
  std::shared_lock lock(handle->lock);
  const PhaseIndex& index = handle->Index();
  std::map<std::string, std::map<std::string, uint64_t>> channels;
  for (uint32_t channel = 0; channel < index.channel_count(); ++channel) {
    auto& values = channels[std::string(index.ChannelName(channel))];
    const PhaseIndex::LabelRange labels = index.ChannelLabels(channel);
    for (uint32_t label = labels.first; label < labels.first + labels.count; ++label) {
      values[std::string(index.LabelValue(label))] = index.LabelPhaseCount(label);
    }
  }
  return channels;
}

using PhaseRow = std::tuple<std::string, std::string, double, double>;

// (channel, value, start_ms, end_ms) of every phase of `key`, by start time,
// then channel and value; NotFoundError when the key has no phases.
std::vector<PhaseRow> Phases(const py::object& database, const std::string& key) {
  DatabaseHandle handle = HandleOf(database);
  py::gil_scoped_release release;
  std::shared_lock lock(handle->lock);
  const PhaseIndex& index = handle->Index();
  const std::optional<uint32_t> motion = index.FindMotion(key);
  if (!motion) throw StatusError(Status::NotFound("no phases for motion key '" + key + "'"));
  std::vector<PhaseRow> rows;
  for (uint32_t label = 0; label < index.label_count(); ++label) {
    const uint32_t group = index.LowerBoundGroup(label, *motion);
    if (group == index.GroupCount(label) || index.GroupMotion(label, group) != *motion) continue;
    const std::string channel(index.ChannelName(index.LabelChannel(label)));
    const std::string value(index.LabelValue(label));
    const PhaseIndex::IntervalRange intervals = index.GroupIntervals(label, group);
    for (uint64_t i = intervals.first; i < intervals.first + intervals.count; ++i) {
      const PhaseInterval interval = index.Interval(i);
      rows.emplace_back(channel, value, static_cast<double>(interval.start_us) / 1000.0,
                        static_cast<double>(interval.end_us) / 1000.0);
    }
  }
  std::sort(rows.begin(), rows.end(), [](const PhaseRow& a, const PhaseRow& b) {
    return std::tie(std::get<2>(a), std::get<0>(a), std::get<1>(a), std::get<3>(a)) <
           std::tie(std::get<2>(b), std::get<0>(b), std::get<1>(b), std::get<3>(b));
  });
  return rows;
}

}  // namespace

void BindPhases(py::module_& m) {
  py::object database = m.attr("Database");
  database.attr("channels") = py::cpp_function(
      &Channels, py::name("channels"), py::is_method(database),
      "The phase index's channels (ELAN tiers, ANVIL tracks): {channel: {value: number of "
      "phases}} over every motion, as `mocapdb phases DB`.");
  database.attr("phases") = py::cpp_function(
      &Phases, py::name("phases"), py::is_method(database), py::arg("key"),
      "The phases of motion `key`: [(channel, value, start_ms, end_ms)] by start time. "
      "NotFoundError when the key has no phases.");
}

}  // namespace mocapdb::python
