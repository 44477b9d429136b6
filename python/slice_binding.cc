// Motion[a:b]: a frame range of a stored motion, whose arrays are views of the
// motion's own where the layout allows (spec/python.md, "Slicing").
#include <pybind11/stl.h>

#include <string>

#include "python/binding.h"
#include "python/motion_binding.h"

namespace mocapdb::python {
namespace {

struct MotionSlice {
  py::object motion;  // the mocapdb.Motion sliced (keeps it, so the database, alive)
  FrameRange frames;
};

py::slice SliceOf(const MotionSlice& s) {
  return py::slice(py::int_(s.frames.begin), py::int_(s.frames.end), py::none());
}

py::object ReadOnly(py::object array) {
  array.attr("setflags")(py::arg("write") = false);
  return array;
}

MotionSlice Slice(const py::object& motion, const py::slice& frames) {
  const StoredMotion& stored = motion.cast<const StoredMotion&>();
  return MotionSlice{motion, FramesOf(frames, stored.ref.frame_count())};
}

// The motion's strided view, sliced (still a view); else a verified copy of
// these frames only.
py::object Rotations(const MotionSlice& s) {
  if (s.motion.attr("rotations_is_view").cast<bool>()) {
    return py::object(s.motion.attr("rotations")[SliceOf(s)]);
  }
  return ReadOnly(s.motion.attr("get")(py::arg("frames") = SliceOf(s)));
}

}  // namespace

void BindSlice(py::module_& m) {
  py::class_<MotionSlice>(m, "MotionSlice",
                          "Frames [start_frame, end_frame) of a Motion (motion[a:b], step 1). "
                          "Its arrays are views of the motion's where the layout allows.")
      .def_property_readonly(
          "key", [](const MotionSlice& s) { return s.motion.attr("key"); }, "The motion's key.")
      .def_property_readonly(
          "start_frame", [](const MotionSlice& s) { return s.frames.begin; },
          "The first frame, in the motion's numbering.")
      .def_property_readonly(
          "end_frame", [](const MotionSlice& s) { return s.frames.end; }, "The end (exclusive).")
      .def_property_readonly(
          "frame_count", [](const MotionSlice& s) { return s.frames.size(); }, "end - start.")
      .def_property_readonly(
          "joint_count", [](const MotionSlice& s) { return s.motion.attr("joint_count"); }, "")
      .def_property_readonly(
          "frame_time", [](const MotionSlice& s) { return s.motion.attr("frame_time"); },
          "Seconds per frame, as the motion's.")
      .def_property_readonly(
          "skeleton", [](const MotionSlice& s) { return s.motion.attr("skeleton"); }, "")
      .def_property_readonly("rotations", &Rotations,
                             "float32 (frames, joints, 4), read-only: a view when the motion's "
                             "`rotations` is one (`rotations_is_view`), else a verified copy "
                             "of these frames.")
      .def(
          "joint_rotations",
          [](const MotionSlice& s, py::object joint) {
            return py::object(s.motion.attr("joint_rotations")(joint)[SliceOf(s)]);
          },
          py::arg("joint"), "float32 (frames, 4): the motion's joint_rotations(joint), sliced.")
      .def_property_readonly(
          "root",
          [](const MotionSlice& s) { return py::object(s.motion.attr("root")[SliceOf(s)]); },
          "float32 (frames, 3): the motion's root, sliced.")
      .def(
          "read", [](const MotionSlice& s) { return s.motion.attr("read")(SliceOf(s)); },
          "These frames as an in-memory MotionData (verified copy; for write_bvh).")
      .def("__len__", [](const MotionSlice& s) { return s.frames.size(); })
      .def("__repr__", [](const MotionSlice& s) {
        return "<mocapdb.MotionSlice '" + s.motion.attr("key").cast<std::string>() + "' frames " +
               std::to_string(s.frames.begin) + ":" + std::to_string(s.frames.end) + ">";
      });
  py::object motion = m.attr("Motion");
  motion.attr("__getitem__") =
      py::cpp_function(&Slice, py::name("__getitem__"), py::is_method(motion), py::arg("frames"),
                       "motion[a:b]: frames a to b-1 as a MotionSlice (step 1; negative and "
                       "open ends as for a list).");
}

}  // namespace mocapdb::python
