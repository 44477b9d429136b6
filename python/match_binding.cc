// Database.match and Database.features: motion matching over the stored pose
// features (spec/features.md sections 5 and 6) through the C++ PoseIndex,
// opened on first use and kept until the next commit or refresh
// (SharedDatabase::Poses).
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "mocapdb/phase_query.h"
#include "mocapdb/pose_index.h"
#include "python/binding.h"
// Not public yet: the reader of a motion's stored feature section (the raw values).
#include "mocapdb/feature_store.h"
#include "mocapdb/pose_cost.h"

namespace mocapdb::python {
namespace {

// A PoseMatch with its key owned (PoseMatch borrows it from the index).
struct Match {
  std::string key;
  uint32_t frame = 0;
  float cost = 0.0f;
  std::optional<std::tuple<int64_t, uint32_t, uint32_t>> segment;  // index, start, end
  std::vector<std::pair<std::string, double>> cost_parts;          // (feature, cost): ExplainCost
  double continuation_bias = 0.0;
  std::vector<std::pair<std::string, double>> cost_groups;  // (group, cost): ExplainCost
};

struct MatchResult {
  std::vector<Match> matches;
  bool budget_exhausted = false;
  uint64_t candidate_frames = 0;
  uint64_t evaluated_frames = 0;
  std::vector<std::pair<std::string, std::string>> left_out;  // (key, reason), PoseIndex::left_out
};

// A frame number: TypeError when not an int, ValueError outside [0, 2^32 - 1].
uint32_t FrameArgument(py::handle value, const std::string& name) {
  const std::optional<long long> frame = IntegerArgument(value, name);
  if (!frame || *frame < 0 || *frame > std::numeric_limits<uint32_t>::max()) {
    throw py::value_error(name + " " + std::string(py::str(value)) + " out of range");
  }
  return static_cast<uint32_t>(*frame);
}

// (key, frame) as a PoseLocation; TypeError otherwise.
PoseLocation LocationOf(const py::object& after) {
  if (!py::isinstance<py::tuple>(after) || py::len(after) != 2) {
    throw py::type_error("after: expected a (key, frame) tuple");
  }
  py::tuple pair = after.cast<py::tuple>();
  if (!py::isinstance<py::str>(pair[0]) || !py::isinstance<py::int_>(pair[1])) {
    throw py::type_error("after: expected a (key, frame) tuple of a str and an int");
  }
  return PoseLocation{pair[0].cast<std::string>(), FrameArgument(pair[1], "after: frame")};
}

std::vector<ExcludedFrames> ExclusionsOf(const py::object& exclude) {
  std::vector<ExcludedFrames> out;
  if (exclude.is_none()) return out;
  for (py::handle item : exclude) {
    if (!py::isinstance<py::tuple>(item) || py::len(item) != 3 ||
        !py::isinstance<py::str>(py::reinterpret_borrow<py::tuple>(item)[0])) {
      throw py::type_error("exclude: expected (key, start, end) tuples of a str and two ints");
    }
    py::tuple range = py::reinterpret_borrow<py::tuple>(item);
    const std::string key = range[0].cast<std::string>();
    const uint32_t begin = FrameArgument(range[1], "exclude: start");
    const uint32_t end = FrameArgument(range[2], "exclude: end");
    if (end < begin) throw py::value_error("exclude: end before start for '" + key + "'");
    out.push_back(ExcludedFrames{key, {begin, end}});
  }
  return out;
}

// The result with every field owned, each match's cost explained (ExplainCost). PoseMatch::key
// borrows `index`, which a refresh on another thread drops as soon as the lock is released:
// REQUIRES the lock held.
MatchResult OwnedResult(const PoseSearchResult& result, const PoseIndex& index,
                        std::span<const float> query, const PoseSearchOptions& options) {
  MatchResult out{
      {}, result.budget_exhausted, result.candidate_frames, result.evaluated_frames, {}};
  for (const LeftOutMotion& left : index.left_out())
    out.left_out.emplace_back(left.key, left.reason);
  out.matches.reserve(result.matches.size());
  for (const PoseMatch& m : result.matches) {
    const CostBreakdown parts = ValueOrThrow(ExplainCost(index, query, m, options));
    Match match{std::string(m.key), m.frame, m.cost, std::nullopt, {}, parts.continuation_bias, {}};
    for (const FeatureCost& feature : parts.features) {
      match.cost_parts.emplace_back(feature.feature, feature.cost);
    }
    for (const GroupCost& group : parts.groups)
      match.cost_groups.emplace_back(group.group, group.cost);
    if (m.segment >= 0) {
      match.segment = std::make_tuple(m.segment, m.segment_frames.begin, m.segment_frames.end);
    }
    out.matches.push_back(std::move(match));
  }
  return out;
}

MatchResult MatchFrames(const py::object& database, const py::object& after,
                        const py::object& features, size_t k,
                        const std::optional<std::string>& query, uint32_t exclude_near,
                        const py::object& exclude, uint32_t end_margin, double bias,
                        std::optional<uint64_t> budget_us) {
  if (after.is_none() == features.is_none()) {
    throw py::type_error("match: give exactly one of after=(key, frame) and features=");
  }
  if (k == 0) throw py::value_error("k: must be >= 1");
  DatabaseHandle handle = HandleOf(database);
  PoseSearchOptions options;
  options.k = k;
  options.end_margin = end_margin;
  options.excluded = ExclusionsOf(exclude);
  ThrowIfError(CheckContinuationBias(bias, "bias"));
  // Saturated: above 2^63 - 1 the signed count would turn negative.
  if (budget_us)
    options.budget = std::chrono::microseconds(std::min<uint64_t>(*budget_us, INT64_MAX));
  std::optional<PoseLocation> current;
  if (!after.is_none()) current = LocationOf(after);
  std::vector<float> raw;
  if (!features.is_none()) {
    auto array = features.cast<py::array_t<float, py::array::c_style | py::array::forcecast>>();
    if (array.ndim() != 1) throw py::value_error("features: expected a 1-D array");
    raw.assign(array.data(), array.data() + array.shape(0));
  }

  py::gil_scoped_release release;
  std::shared_lock lock(handle->lock);
  const PoseIndex& index = handle->Poses();
  if (query) options.filter = ValueOrThrow(PhaseQuery::Parse(*query, handle->Index()));
  std::vector<float> normalised;
  if (current) {
    const uint32_t frame = current->frame;
    options.excluded.push_back({current->key,
                                {frame > exclude_near ? frame - exclude_near : 0,
                                 static_cast<uint32_t>(std::min<uint64_t>(
                                     uint64_t{frame} + exclude_near + 1, UINT32_MAX))}});
    options.current = current;
    options.continuation_bias = static_cast<float>(bias);
    normalised = ValueOrThrow(index.StoredFeatures(current->key, frame));
  } else {
    if (raw.size() != index.dimensions()) {
      throw StatusError(Status::InvalidArgument("features: " + std::to_string(raw.size()) +
                                                " values given, the schema has " +
                                                std::to_string(index.dimensions())));
    }
    normalised = index.Normalise(raw);
  }
  return OwnedResult(ValueOrThrow(index.Search(normalised, options)), index, normalised, options);
}

// (frames, dimensions) float32: the stored features of every frame of `key`,
// raw or normalised as the index compares them; NaN rows for incomplete frames.
py::array Features(const py::object& database, const std::string& key, bool normalised) {
  DatabaseHandle handle = HandleOf(database);
  std::vector<float> values;
  py::ssize_t frames = 0;
  py::ssize_t dims = 0;
  {
    py::gil_scoped_release release;
    std::shared_lock lock(handle->lock);
    const PoseIndex& index = handle->Poses();
    const Database& db = handle->DatabaseOf(key);
    MotionRef ref = ValueOrThrow(db.Find(key));
    frames = ref.frame_count();
    dims = index.dimensions();
    values.assign(size_t(frames) * size_t(dims), std::numeric_limits<float>::quiet_NaN());
    FeatureSectionView stored = ValueOrThrow(ReadMotionFeatures(db, ref, index.schema()));
    for (uint32_t f = 0; f < ref.frame_count(); ++f) {
      if (stored.flags[f] == 0) continue;  // incomplete: samples outside the motion
      std::span<const float> row = stored.values.subspan(size_t(f) * size_t(dims), size_t(dims));
      if (normalised) {
        std::vector<float> scaled = index.Normalise(row);
        std::copy(scaled.begin(), scaled.end(), values.begin() + size_t(f) * size_t(dims));
      } else {
        std::copy(row.begin(), row.end(), values.begin() + size_t(f) * size_t(dims));
      }
    }
  }
  py::array_t<float> array = NewFloatArray({frames, dims});
  std::copy(values.begin(), values.end(), array.mutable_data());
  return array;
}

std::string Repr(const MatchResult& r) {
  std::string text = "<mocapdb.MatchResult " + std::to_string(r.matches.size()) + " matches";
  if (!r.matches.empty()) {
    text += ", best '" + r.matches.front().key + "'@" + std::to_string(r.matches.front().frame) +
            " cost " + std::to_string(r.matches.front().cost);
  }
  text += "; " + std::to_string(r.evaluated_frames) + " of " + std::to_string(r.candidate_frames) +
          " candidate frames evaluated";
  if (!r.left_out.empty()) text += ", " + std::to_string(r.left_out.size()) + " motions left out";
  return text + (r.budget_exhausted ? ", budget exhausted>" : ">");
}

}  // namespace

void BindMatch(py::module_& m) {
  py::class_<Match>(m, "Match", "One frame found by Database.match.")
      .def_readonly("key", &Match::key, "The motion key.")
      .def_readonly("frame", &Match::frame, "The frame (0-based).")
      .def_readonly("cost", &Match::cost, "Weighted squared distance of the normalised features.")
      .def_readonly("segment", &Match::segment,
                    "With query=: (hit index, start frame, end frame) of the hit the frame lies "
                    "in; None otherwise.")
      .def_readonly("cost_parts", &Match::cost_parts,
                    "(feature, cost) per feature of the schema: with continuation_bias they "
                    "sum to cost up to float rounding (spec/features.md 6.2).")
      .def_readonly("continuation_bias", &Match::continuation_bias,
                    "-bias for the frame that continues after=, else 0.")
      .def_readonly("cost_groups", &Match::cost_groups,
                    "(group, cost) per group the schema names, then ('other', cost) for the "
                    "features in none; empty without groups. With continuation_bias they sum "
                    "to cost like cost_parts (spec/features.md 6.2).")
      .def("__repr__", [](const Match& match) {
        return "<mocapdb.Match '" + match.key + "'@" + std::to_string(match.frame) + " cost " +
               std::to_string(match.cost) + ">";
      });
  py::class_<MatchResult>(m, "MatchResult",
                          "What Database.match found: `matches` (iterable, len) and counts.")
      .def_readonly("matches", &MatchResult::matches, "Ascending cost, then key, then frame.")
      .def_readonly("budget_exhausted", &MatchResult::budget_exhausted,
                    "True when budget_us stopped the scan (the matches may not be exact).")
      .def_readonly("candidate_frames", &MatchResult::candidate_frames,
                    "Frames that passed the query and exclusions.")
      .def_readonly("evaluated_frames", &MatchResult::evaluated_frames,
                    "Frames whose cost was computed (the rest were bounded out).")
      .def_readonly("left_out", &MatchResult::left_out,
                    "(key, reason) of each motion not searched and why: no features, stale, a "
                    "role unbound, too short (spec/features.md 4.3).")
      .def("__len__", [](const MatchResult& r) { return r.matches.size(); })
      .def("__repr__", [](const MatchResult& r) { return Repr(r); })
      .def("__getitem__",
           [](const MatchResult& r, py::ssize_t i) {
             if (i < 0) i += static_cast<py::ssize_t>(r.matches.size());
             if (i < 0 || size_t(i) >= r.matches.size()) throw py::index_error("match index");
             return r.matches[size_t(i)];
           })
      .def(
          "__iter__",
          [](const MatchResult& r) {
            return py::make_iterator(r.matches.begin(), r.matches.end());
          },
          py::keep_alive<0, 1>());

  py::object database = m.attr("Database");
  database.attr("match") = py::cpp_function(
      &MatchFrames, py::name("match"), py::is_method(database), py::kw_only(),
      py::arg("after") = py::none(), py::arg("features") = py::none(), py::arg("k") = 5,
      py::arg("query") = py::none(), py::arg("exclude_near") = 10, py::arg("exclude") = py::none(),
      py::arg("end_margin") = 0, py::arg("bias") = 0.0, py::arg("budget_us") = py::none(),
      "Motion matching: the k frames of the database whose pose features are nearest "
      "(weighted squared distance of normalised features, exact; ties by key, then frame). "
      "The query is after=(key, frame), a stored complete frame (frames key[frame - "
      "exclude_near : frame + exclude_near + 1] are left out and `bias` lowers the cost of "
      "frame + 1), or features=, a raw feature vector (Database.features(key)[f] is one). "
      "query: a PhaseQuery; only frames inside its hits, each match naming its hit. exclude: "
      "(key, start, end) frame ranges left out. end_margin: frames this close to the end of a "
      "motion are not returned. budget_us: stop after that long with the best so far "
      "(MatchResult.budget_exhausted). NotFoundError when the database has no features. "
      "Releases the GIL.");
  database.attr("features") = py::cpp_function(
      &Features, py::name("features"), py::is_method(database), py::arg("key"), py::kw_only(),
      py::arg("normalised") = false,
      "float32 (frames, dimensions): the stored pose features of every frame of `key` (a "
      "copy), raw, or normalised and weighted as match compares them (normalised=True). Rows "
      "of incomplete frames (samples outside the motion) are NaN. Database.feature_names() "
      "names the columns. Releases the GIL.");
  database.attr("feature_names") = py::cpp_function(
      [](const py::object& self) {
        DatabaseHandle handle = HandleOf(self);
        std::shared_lock lock(handle->lock);
        return handle->Poses().schema().DimensionNames();
      },
      py::name("feature_names"), py::is_method(database),
      "The name of each feature dimension, in column order.");
}

}  // namespace mocapdb::python
