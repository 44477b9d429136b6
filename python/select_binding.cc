// Database.select: the paper's Algorithm 1 (select/selector.h) over a lazy PhaseQuery.
#include <pybind11/stl.h>

#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mocapdb/candidate_source.h"
#include "mocapdb/motion_store.h"
#include "mocapdb/phase_query.h"
#include "mocapdb/selector.h"
#include "python/binding.h"
#include "python/skeleton_binding.h"

namespace mocapdb::python {
namespace {

// A Choice with its fetched frames as an owned array.
struct PyChoice {
  std::string key;
  uint32_t start_frame = 0;
  uint32_t end_frame = 0;
  double distance = 0.0;
  bool under_threshold = false;
  uint64_t iteration = 0;
  py::object rotations;  // (frames, joints, 4) float32 copy, or None
};

struct PyReport {
  std::vector<PyChoice> choices;
  uint64_t iterations = 0;
  uint64_t abandoned = 0;
  uint64_t skipped = 0;
  bool budget_exhausted = false;
  py::dict times;
};

py::object RotationsOf(const Motion& frames) {
  py::ssize_t m = static_cast<py::ssize_t>(frames.joint_count());
  py::array_t<float> array({py::ssize_t{frames.frame_count}, m, py::ssize_t{4}});
  std::memcpy(array.mutable_data(), frames.rotations.data(),
              frames.rotations.size() * sizeof(Quat));
  return array;
}

SelectOptions OptionsOf(const std::optional<std::string>& mode, double threshold, uint32_t window,
                        std::optional<uint64_t> budget_us, std::optional<uint32_t> band,
                        bool fetch) {
  SelectOptions options;
  if (mode) {
    ThrowIfError(ParseSelectMode(*mode, &options));
  } else {
    options.mode = DefaultSelectMode(threshold);
  }
  options.threshold = threshold;
  options.window = window;
  options.budget_us = budget_us;
  options.dtw.band_radius = band;
  options.fetch_frames = fetch;
  ThrowIfError(options.Validate());
  return options;
}

// The rule `pick` and `k` ask for as ParseSelectMode's text ("first", "best",
// "k=K"), with `mode`, the old spelling of `pick` (spec/python.md, "Renamed"),
// still read after a DeprecationWarning; nullopt for the default.
std::optional<std::string> PickOf(std::optional<std::string> pick,
                                  const std::optional<std::string>& mode,
                                  std::optional<uint32_t> k) {
  if (mode) {
    if (pick) throw py::value_error("give pick= alone (mode= is its old spelling)");
    if (PyErr_WarnEx(PyExc_DeprecationWarning, "mode= is now pick= (and mode='k=K' is k=K)", 1) !=
        0) {
      throw py::error_already_set();
    }
    pick = mode;
  }
  if (!k) return pick;
  if (pick.value_or("best") != "best") {
    throw py::value_error("k= goes with pick='best' (the k nearest) or alone");
  }
  return "k=" + std::to_string(*k);
}

PyReport Select(const py::object& database, const std::string& after, const std::string& text,
                std::optional<uint32_t> end_frame, const std::optional<std::string>& pick,
                std::optional<uint32_t> k, double threshold, uint32_t window,
                std::optional<uint64_t> budget_us, std::optional<uint32_t> band,
                const py::object& joints, bool fetch, const std::optional<std::string>& mode) {
  DatabaseHandle handle = HandleOf(database);
  SelectOptions options =
      OptionsOf(PickOf(pick, mode, k), threshold, window, budget_us, band, fetch);
  std::vector<uint32_t> metric_joints;
  if (!joints.is_none()) {
    std::shared_lock lock(handle->lock);
    const Database& db = handle->DatabaseOf(after);
    MotionRef current = ValueOrThrow(db.Find(after));
    metric_joints = JointIndices(*ValueOrThrow(db.GetSkeleton(current)), joints);
  }
  SelectionReport report = [&] {
    py::gil_scoped_release release;
    std::shared_lock lock(handle->lock);
    // A catalog's store gives the current motion a skeleton id its shards' candidates share.
    std::unique_ptr<MotionStore> store = handle->NewMotionStore();
    MotionRef current = ValueOrThrow(store->Find(after));
    FrameMetric metric = FrameMetric::AllJoints(current.joint_count());
    if (!metric_joints.empty()) {
      std::vector<JointWeight> weights;
      for (uint32_t joint : metric_joints) weights.push_back(JointWeight{joint, 1.0f});
      metric = ValueOrThrow(FrameMetric::Subset(weights, current.joint_count()));
    }
    const PhaseIndex& index = handle->Index();
    PhaseQuery query = ValueOrThrow(PhaseQuery::Parse(text, index));
    Selector selector = ValueOrThrow(Selector::Create(store.get(), options));
    ThrowIfError(selector.SetCurrent(current, end_frame, metric));
    QueryCandidateSource candidates(ValueOrThrow(QueryCursor::Open(index, query)));
    return ValueOrThrow(selector.Select(&candidates));
  }();
  PyReport out{
      {}, report.iterations, report.abandoned, report.skipped, report.budget_exhausted, py::dict()};
  for (const Choice& choice : report.choices) {
    out.choices.push_back(PyChoice{
        choice.key, choice.start_frame, choice.end_frame, choice.distance, choice.under_threshold,
        choice.iteration, choice.frames.skeleton ? RotationsOf(choice.frames) : py::none()});
  }
  out.times["query_us"] = report.times.query_us;
  out.times["dtw_us"] = report.times.dtw_us;
  out.times["get_us"] = report.times.get_us;
  return out;
}

}  // namespace

void BindSelect(py::module_& m) {
  py::class_<PyChoice>(m, "Choice", "A selected candidate segment.")
      .def_readonly("key", &PyChoice::key, "The motion key.")
      .def_readonly("start_frame", &PyChoice::start_frame, "First frame of the segment.")
      .def_readonly("end_frame", &PyChoice::end_frame, "End frame (exclusive).")
      .def_readonly("distance", &PyChoice::distance, "DTW distance to the current motion's end.")
      .def_readonly("under_threshold", &PyChoice::under_threshold, "Whether distance < threshold.")
      .def_readonly("iteration", &PyChoice::iteration,
                    "Its 1-based position among the candidates tried.")
      .def_readonly("rotations", &PyChoice::rotations,
                    "float32 (frames, joints, 4) copy of the segment (fetch=True), else None.")
      .def("__repr__", [](const PyChoice& c) {
        return "<mocapdb.Choice '" + c.key + "' " + std::to_string(c.start_frame) + ":" +
               std::to_string(c.end_frame) + " distance " + std::to_string(c.distance) + ">";
      });
  py::class_<PyReport>(m, "SelectionReport", "What Database.select found and how long it took.")
      .def_readonly("choices", &PyReport::choices,
                    "first/best: at most one Choice; k=K: up to K, nearest first.")
      .def_readonly("iterations", &PyReport::iterations, "Candidates compared.")
      .def_readonly("abandoned", &PyReport::abandoned, "Of those, stopped early by a bound.")
      .def_readonly("skipped", &PyReport::skipped,
                    "Candidates not comparable (no raw data, other skeleton).")
      .def_readonly("budget_exhausted", &PyReport::budget_exhausted,
                    "True when the time budget stopped the loop.")
      .def_readonly("times", &PyReport::times,
                    "Microseconds spent: {'query_us', 'dtw_us', 'get_us'} (Figure 5).")
      .def("__repr__", [](const PyReport& r) {
        std::string chosen = r.choices.empty()
                                 ? "no choice"
                                 : "'" + r.choices.front().key + "' " +
                                       std::to_string(r.choices.front().start_frame) + ":" +
                                       std::to_string(r.choices.front().end_frame) + " distance " +
                                       std::to_string(r.choices.front().distance);
        if (r.choices.size() > 1)
          chosen += " and " + std::to_string(r.choices.size() - 1) + " more";
        return "<mocapdb.SelectionReport " + chosen + " of " + std::to_string(r.iterations) +
               " compared (" + std::to_string(r.abandoned) + " abandoned, " +
               std::to_string(r.skipped) + " skipped" +
               (r.budget_exhausted ? ", budget exhausted" : "") + ")>";
      });

  py::object database = m.attr("Database");
  database.attr("select") = py::cpp_function(
      &Select, py::name("select"), py::is_method(database), py::arg("after"), py::arg("query"),
      py::kw_only(), py::arg("end_frame") = py::none(), py::arg("pick") = py::none(),
      py::arg("k") = py::none(), py::arg("threshold") = std::numeric_limits<double>::infinity(),
      py::arg("window") = 10, py::arg("budget_us") = py::none(), py::arg("band") = py::none(),
      py::arg("joints") = py::none(), py::arg("fetch") = true, py::arg("mode") = py::none(),
      "Algorithm 1: the candidate of PhaseQuery `query` that best continues motion `after` "
      "(its last `window` frames before `end_frame`, default its end), by DTW over the "
      "quaternions of `joints` (default all). pick: 'first' (the paper: the first under "
      "`threshold`) or 'best'; k=K the K nearest; by default first with a threshold, best "
      "without, as `mocapdb select`. mode= is the old spelling of pick= (mode='k=K' of k=K). "
      "budget_us stops after that many microseconds; band is a "
      "Sakoe-Chiba radius. fetch=True copies the chosen frames into Choice.rotations. "
      "Releases the GIL.");
}

}  // namespace mocapdb::python
