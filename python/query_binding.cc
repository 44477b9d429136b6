// Database.query: PhaseQuery hits as records, a lazy iterator, or a structured array.
#include <pybind11/stl.h>

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mocapdb/phase_query.h"
#include "python/binding.h"

namespace mocapdb::python {
namespace {

struct Phase {
  std::string channel;
  std::string value;
  double start_ms = 0.0;
  double end_ms = 0.0;
};

// A hit with its strings owned (QueryHit borrows them from the index).
struct Hit {
  std::string key;
  double start_ms = 0.0;
  double end_ms = 0.0;
  std::optional<uint32_t> start_frame;
  std::optional<uint32_t> end_frame;
  std::vector<Phase> phases;
};

Hit OwnedHit(const QueryHit& hit) {
  Hit owned{std::string(hit.key), hit.start_ms, hit.end_ms, hit.start_frame, hit.end_frame, {}};
  for (const MatchedPhase& phase : hit.phases) {
    owned.phases.push_back(
        Phase{std::string(phase.channel), std::string(phase.value), phase.start_ms, phase.end_ms});
  }
  return owned;
}

// The lazy form: each next() does the work for one hit only. Holds the
// database (the cursor reads the index in the map).
struct HitIterator {
  DatabaseHandle owner;
  QueryCursor cursor;
  QueryHit hit;

  Hit Next() {
    bool more = [&] {
      py::gil_scoped_release release;
      std::shared_lock lock(owner->lock);
      return cursor.Next(&hit);
    }();
    if (!more) throw py::stop_iteration();
    return OwnedHit(hit);
  }
};

size_t LimitOf(const std::optional<size_t>& limit) {
  return limit.value_or(std::numeric_limits<size_t>::max());
}

std::vector<Hit> EvaluateEagerly(const DatabaseHandle& handle, const std::string& text,
                                 size_t limit) {
  py::gil_scoped_release release;
  std::shared_lock lock(handle->lock);
  const PhaseIndex& index = handle->Index();
  PhaseQuery query = ValueOrThrow(PhaseQuery::Parse(text, index));
  std::vector<QueryHit> hits = ValueOrThrow(Evaluate(index, query, limit));
  std::vector<Hit> owned;
  owned.reserve(hits.size());
  for (const QueryHit& hit : hits) owned.push_back(OwnedHit(hit));
  return owned;
}

// key (unicode, as long as the longest), start_ms, end_ms, start_frame and
// end_frame (-1 when the motion has no raw data).
py::object HitArray(const std::vector<Hit>& hits) {
  size_t longest = 1;
  for (const Hit& hit : hits) longest = std::max(longest, hit.key.size());
  py::module_ numpy = py::module_::import("numpy");
  py::list fields;
  fields.append(py::make_tuple("key", "U" + std::to_string(longest)));
  fields.append(py::make_tuple("start_ms", "f8"));
  fields.append(py::make_tuple("end_ms", "f8"));
  fields.append(py::make_tuple("start_frame", "i8"));
  fields.append(py::make_tuple("end_frame", "i8"));
  py::list rows;
  for (const Hit& hit : hits) {
    rows.append(py::make_tuple(hit.key, hit.start_ms, hit.end_ms,
                               hit.start_frame ? int64_t{*hit.start_frame} : int64_t{-1},
                               hit.end_frame ? int64_t{*hit.end_frame} : int64_t{-1}));
  }
  return numpy.attr("array")(rows, numpy.attr("dtype")(fields));
}

py::object Query(const py::object& database, const std::string& text, bool lazy,
                 std::optional<size_t> limit, bool as_array) {
  DatabaseHandle handle = HandleOf(database);
  if (lazy) {
    if (as_array) throw py::value_error("lazy=True and as_array=True exclude each other");
    if (limit) throw py::value_error("limit applies to eager queries; stop iterating instead");
    std::optional<QueryCursor> cursor;
    {
      py::gil_scoped_release release;
      std::shared_lock lock(handle->lock);
      const PhaseIndex& index = handle->Index();
      PhaseQuery query = ValueOrThrow(PhaseQuery::Parse(text, index));
      cursor.emplace(ValueOrThrow(QueryCursor::Open(index, query)));
    }
    return py::cast(HitIterator{handle, std::move(*cursor), {}});
  }
  std::vector<Hit> hits = EvaluateEagerly(handle, text, LimitOf(limit));
  if (as_array) return HitArray(hits);
  return py::cast(std::move(hits));
}

std::string Repr(const Hit& hit) {
  std::string frames;
  if (hit.start_frame && hit.end_frame) {
    frames = " frames " + std::to_string(*hit.start_frame) + ":" + std::to_string(*hit.end_frame);
  }
  return "<mocapdb.Hit '" + hit.key + "' " + std::to_string(hit.start_ms) + "-" +
         std::to_string(hit.end_ms) + " ms" + frames + ">";
}

}  // namespace

void BindQuery(py::module_& m) {
  py::class_<Phase>(m, "Phase", "One phase that contributed to a hit, with its own interval.")
      .def_readonly("channel", &Phase::channel, "The channel (ELAN tier, ANVIL track[attr]).")
      .def_readonly("value", &Phase::value, "The phase's value.")
      .def_readonly("start_ms", &Phase::start_ms, "Start, milliseconds.")
      .def_readonly("end_ms", &Phase::end_ms, "End, milliseconds.")
      .def("__repr__",
           [](const Phase& p) { return "<mocapdb.Phase " + p.channel + "=" + p.value + ">"; });
  py::class_<Hit>(m, "Hit", "A segment of one motion where the query holds.")
      .def_readonly("key", &Hit::key, "The motion key.")
      .def_readonly("start_ms", &Hit::start_ms, "Start, milliseconds.")
      .def_readonly("end_ms", &Hit::end_ms, "End, milliseconds.")
      .def_readonly("start_frame", &Hit::start_frame,
                    "First frame, or None when the database has no raw motion for the key.")
      .def_readonly("end_frame", &Hit::end_frame, "End frame (exclusive), or None.")
      .def_readonly("phases", &Hit::phases, "The matched phases, in the query's order.")
      .def("__repr__", &Repr);
  py::class_<HitIterator>(m, "HitIterator",
                          "The hits of a lazy query; each step does the work for one hit only.")
      .def("__iter__", [](HitIterator& self) -> HitIterator& { return self; })
      .def("__next__", &HitIterator::Next);

  py::object database = m.attr("Database");
  database.attr("query") = py::cpp_function(
      &Query, py::name("query"), py::is_method(database), py::arg("expr"), py::arg("lazy") = false,
      py::arg("limit") = py::none(), py::arg("as_array") = false,
      "Runs a PhaseQuery ('Dribble=ForwardD & Hand=Rhand', see spec/phase-query.md). Eager: "
      "a list of Hit in (key, start, end) order, at most `limit`; as_array=True: a numpy "
      "structured array (key, start_ms, end_ms, start_frame, end_frame; -1 without raw data). "
      "lazy=True: a HitIterator. Bad text raises InvalidArgumentError with the column and the "
      "nearest known name. Releases the GIL.");
}

}  // namespace mocapdb::python
