// Database.sample and mocapdb.Sampler: the pose of a stored motion at a time t
// in seconds (spec/sampling.md), as numpy arrays, with `out=` buffers so that
// a sampling loop allocates nothing.
//
// One sample costs a few hundred nanoseconds in C++, less than releasing and
// retaking the GIL, so Sampler.sample and Database.sample keep the GIL;
// Sampler.sample_many (a whole array of times) releases it.
#include <pybind11/stl.h>

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "mocapdb/sample.h"
#include "python/binding.h"
#include "python/skeleton_binding.h"

namespace mocapdb::python {
namespace {

SampleRounding RoundingOf(const std::string& text) {
  if (text == "floor") return SampleRounding::kFloor;
  if (text == "nearest") return SampleRounding::kNearest;
  if (text == "interpolate") return SampleRounding::kInterpolate;
  throw py::value_error("rounding: expected 'floor', 'nearest' or 'interpolate', not '" + text +
                        "'");
}

SampleLooping LoopingOf(const std::string& text) {
  if (text == "clamp") return SampleLooping::kClamp;
  if (text == "wrap") return SampleLooping::kWrap;
  throw py::value_error("looping: expected 'clamp' or 'wrap', not '" + text + "'");
}

// What every sample of one call needs: the motion, the options and the joints
// they point at (SampleOptions::joints borrows `joints`).
struct SampleSetup {
  MotionRef ref;
  std::vector<uint32_t> joints;
  SampleOptions options;

  SampleSetup(const DatabaseHandle& owner, const std::string& key, const std::string& rounding,
              const std::string& looping, const py::object& joint_list) {
    options.rounding = RoundingOf(rounding);
    options.looping = LoopingOf(looping);
    std::shared_lock lock(owner->lock);
    const Database& db = Open(owner);
    ref = ValueOrThrow(db.Find(key));
    if (!joint_list.is_none()) {
      joints = JointIndices(*ValueOrThrow(db.GetSkeleton(ref)), joint_list);
    } else {
      joints.resize(ref.joint_count());
      for (uint32_t j = 0; j < joints.size(); ++j) joints[j] = j;
    }
    options.joints = joints;
  }
  SampleSetup(const SampleSetup&) = delete;
  SampleSetup& operator=(const SampleSetup&) = delete;

  py::ssize_t joint_count() const { return static_cast<py::ssize_t>(joints.size()); }
};

// `out` if given (checked to be of `shape`), else a new array of `shape`.
py::array_t<float> Destination(const py::object& out, std::vector<py::ssize_t> shape,
                               const char* name) {
  return out.is_none() ? NewFloatArray(std::move(shape)) : CheckedFloatOut(out, shape, name);
}

PoseBuffer BufferOf(py::array_t<float>& rotations, py::array_t<float>* root, size_t pose,
                    size_t joints) {
  PoseBuffer buffer;
  buffer.rotations = {reinterpret_cast<Quat*>(rotations.mutable_data()) + pose * joints, joints};
  if (root != nullptr)
    buffer.root_positions = {reinterpret_cast<Vec3*>(root->mutable_data()) + pose, 1};
  return buffer;
}

// mocapdb.Sampler: a C++ Sampler (two cached zstd blocks) with the options
// fixed when it is made. `mutex` makes it safe to share between Python threads
// (sample_many runs without the GIL).
struct PySampler {
  DatabaseHandle owner;
  std::string key;
  std::unique_ptr<SampleSetup> setup;
  std::unique_ptr<Sampler> sampler;
  std::mutex mutex;

  py::array Sample(double t, const py::object& out, const py::object& root_out) {
    py::array_t<float> rotations = Destination(out, {setup->joint_count(), 4}, "out");
    std::optional<py::array_t<float>> root;
    if (!root_out.is_none()) root = Destination(root_out, {3}, "root_out");
    PoseBuffer buffer = BufferOf(rotations, root ? &*root : nullptr, 0, setup->joints.size());
    std::shared_lock lock(owner->lock);
    std::lock_guard guard(mutex);
    ThrowIfError(sampler->Sample(t, setup->options, buffer));
    return rotations;
  }

  py::array SampleMany(const py::array_t<double, py::array::c_style | py::array::forcecast>& times,
                       const py::object& out, const py::object& root_out) {
    if (times.ndim() != 1) throw py::value_error("times: expected a 1-D array of seconds");
    const py::ssize_t n = times.shape(0);
    py::array_t<float> rotations = Destination(out, {n, setup->joint_count(), 4}, "out");
    std::optional<py::array_t<float>> root;
    if (!root_out.is_none()) root = Destination(root_out, {n, 3}, "root_out");
    const double* t = times.data();
    py::gil_scoped_release release;
    std::shared_lock lock(owner->lock);
    std::lock_guard guard(mutex);
    for (py::ssize_t i = 0; i < n; ++i) {
      PoseBuffer buffer =
          BufferOf(rotations, root ? &*root : nullptr, size_t(i), setup->joints.size());
      ThrowIfError(sampler->Sample(t[i], setup->options, buffer));
    }
    return rotations;
  }
};

std::shared_ptr<PySampler> MakeSampler(const py::object& database, const std::string& key,
                                       const std::string& rounding, const std::string& looping,
                                       const py::object& joints) {
  auto made = std::make_shared<PySampler>();
  made->owner = HandleFor(HandleOf(database), key);
  made->key = key;
  made->setup = std::make_unique<SampleSetup>(made->owner, key, rounding, looping, joints);
  std::shared_lock lock(made->owner->lock);
  made->sampler =
      std::make_unique<Sampler>(ValueOrThrow(Sampler::Create(Open(made->owner), made->setup->ref)));
  return made;
}

py::array SampleOnce(const py::object& database, const std::string& key, double t,
                     const std::string& rounding, const std::string& looping,
                     const py::object& joints, const py::object& out, const py::object& root_out) {
  DatabaseHandle owner = HandleFor(HandleOf(database), key);
  SampleSetup setup(owner, key, rounding, looping, joints);
  py::array_t<float> rotations = Destination(out, {setup.joint_count(), 4}, "out");
  std::optional<py::array_t<float>> root;
  if (!root_out.is_none()) root = Destination(root_out, {3}, "root_out");
  PoseBuffer buffer = BufferOf(rotations, root ? &*root : nullptr, 0, setup.joints.size());
  std::shared_lock lock(owner->lock);
  ThrowIfError(Open(owner).Sample(setup.ref, t, setup.options, buffer));
  return rotations;
}

}  // namespace

void BindSample(py::module_& m) {
  m.def("nominal_frame_time", &NominalFrameTime, py::arg("frame_time"),
        "The frame time the time axis uses (spec/sampling.md 1.1): 1/N exactly when "
        "`frame_time` is 1/N (or an NTSC rate) rounded to its decimals (0.016667 -> 1/60), "
        "else `frame_time`.");
  py::class_<PySampler, std::shared_ptr<PySampler>>(
      m, "Sampler",
      "Samples one stored motion many times (Database.sampler). Rounding, looping and joints "
      "are fixed when it is made; each sample allocates nothing in C++ and, with `out=`, "
      "nothing in Python either. A compressed motion keeps two decoded frame blocks cached. "
      "Safe to share between threads (calls are serialized). Keeps the database alive.")
      .def_readonly("key", &PySampler::key, "The motion's key.")
      .def_property_readonly(
          "joints", [](const PySampler& s) { return s.setup->joints; },
          "The joint indices sampled, in output order.")
      .def_property_readonly(
          "frame_count", [](const PySampler& s) { return s.setup->ref.frame_count(); },
          "Frames of the motion.")
      .def_property_readonly(
          "frame_time", [](const PySampler& s) { return s.setup->ref.frame_time(); },
          "Seconds per frame, as the file wrote it.")
      .def_property_readonly(
          "nominal_frame_time",
          [](const PySampler& s) { return NominalFrameTime(s.setup->ref.frame_time()); },
          "The time axis's seconds per frame: 1/N for a frame time written rounded "
          "(spec/sampling.md 1.1); frame i is at i * nominal_frame_time.")
      .def("sample", &PySampler::Sample, py::arg("t"), py::arg("out") = py::none(),
           py::arg("root_out") = py::none(),
           "float32 (joints, 4): the rotations (w, x, y, z) at `t` seconds. out: an existing "
           "float32 array of that shape (C-contiguous, 16-byte aligned) to write into; it is "
           "returned. root_out: a float32 (3,) array that receives the root position. A t that "
           "is NaN or infinite raises InvalidArgumentError. Keeps the GIL (one sample is "
           "cheaper than releasing it).")
      .def("sample_many", &PySampler::SampleMany, py::arg("times"), py::arg("out") = py::none(),
           py::arg("root_out") = py::none(),
           "float32 (len(times), joints, 4): the rotations at each time of the 1-D array `times` "
           "(seconds). out / root_out: existing arrays of shape (n, joints, 4) / (n, 3) to write "
           "into. Releases the GIL.")
      .def("__repr__", [](const PySampler& s) {
        return "<mocapdb.Sampler '" + s.key + "': " + std::to_string(s.setup->joints.size()) +
               " joints>";
      });

  py::object database = m.attr("Database");
  database.attr("sampler") = py::cpp_function(
      &MakeSampler, py::name("sampler"), py::is_method(database), py::arg("key"), py::kw_only(),
      py::arg("rounding") = "interpolate", py::arg("looping") = "clamp",
      py::arg("joints") = py::none(),
      "A Sampler of motion `key`. rounding: 'floor' (the frame before t), 'nearest' (ties go "
      "up) or 'interpolate' (slerp/lerp of the two frames around t); looping: 'clamp' (t held "
      "in [0, last frame]) or 'wrap' (the motion repeats; the seam blends the last frame into "
      "the first); joints: indices or names in the order wanted (default all).");
  database.attr("sample") = py::cpp_function(
      &SampleOnce, py::name("sample"), py::is_method(database), py::arg("key"), py::arg("t"),
      py::kw_only(), py::arg("rounding") = "interpolate", py::arg("looping") = "clamp",
      py::arg("joints") = py::none(), py::arg("out") = py::none(), py::arg("root_out") = py::none(),
      "float32 (joints, 4): the rotations of motion `key` at `t` seconds, with the options of "
      "Database.sampler and the out/root_out of Sampler.sample. For many samples of one motion "
      "a Sampler is cheaper (it resolves the motion once and caches compressed blocks).");
}

}  // namespace mocapdb::python
