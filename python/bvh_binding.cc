// mocapdb.read_bvh / write_bvh and mocapdb.MotionData, a motion in memory.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <string>
#include <variant>

#include "mocapdb/bvh_reader.h"
#include "mocapdb/bvh_writer.h"
#include "python/motion_binding.h"
#include "python/skeleton_binding.h"

namespace mocapdb::python {
namespace {

// A capsule keeping an in-memory motion alive: the base of arrays over its buffers.
py::capsule KeepMotion(const std::shared_ptr<const Motion>& motion) {
  auto* held = new std::shared_ptr<const Motion>(motion);
  return py::capsule(
      held, [](void* pointer) { delete static_cast<std::shared_ptr<const Motion>*>(pointer); });
}

MotionData ReadBvh(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw MissingFileError(path.string());
  Result<BvhDocument> document = [&] {
    py::gil_scoped_release release;
    return ReadBvhFile(path.string());
  }();
  BvhDocument parsed = ValueOrThrow(std::move(document));
  return MotionData{std::make_shared<const Motion>(std::move(parsed.motion)),
                    std::move(parsed.warnings)};
}

void WriteBvh(const std::filesystem::path& path,
              const std::variant<MotionData, StoredMotion>& source, const py::object& frames) {
  if (const auto* data = std::get_if<MotionData>(&source)) {
    FrameRange range = FramesOf(frames, data->motion->frame_count);
    py::gil_scoped_release release;
    ThrowIfError(WriteBvhFile(*data->motion, range, path.string()));
    return;
  }
  const StoredMotion& stored = std::get<StoredMotion>(source);
  Motion motion = ReadStoredMotion(stored, FramesOf(frames, stored.ref.frame_count()));
  py::gil_scoped_release release;
  ThrowIfError(WriteBvhFile(motion, path.string()));
}

}  // namespace

void BindBvh(py::module_& m) {
  py::class_<MotionData>(m, "MotionData",
                         "A motion in memory (read_bvh, Motion.read). Its arrays are read-only "
                         "views of its own buffers and keep it alive.")
      .def_property_readonly(
          "skeleton", [](const MotionData& d) { return PySkeleton{d.motion->skeleton}; },
          "The Skeleton.")
      .def_property_readonly(
          "frame_count", [](const MotionData& d) { return d.motion->frame_count; },
          "Number of frames.")
      .def_property_readonly(
          "joint_count", [](const MotionData& d) { return d.motion->joint_count(); },
          "Number of joints.")
      .def_property_readonly(
          "frame_time", [](const MotionData& d) { return d.motion->frame_time; },
          "Seconds per frame, as in the file.")
      .def_property_readonly(
          "rotations",
          [](const MotionData& d) {
            const Motion& motion = *d.motion;
            py::ssize_t m = static_cast<py::ssize_t>(motion.joint_count());
            return ReadOnlyFloatArray(motion.rotations.data(), {motion.frame_count, m, 4},
                                      {m * 16, 16, 4}, KeepMotion(d.motion));
          },
          "float32 (frames, joints, 4), read-only: w, x, y, z unit quaternions (w >= 0).")
      .def_property_readonly(
          "translations",
          [](const MotionData& d) {
            const Motion& motion = *d.motion;
            py::ssize_t t = static_cast<py::ssize_t>(motion.translated_count());
            return ReadOnlyFloatArray(motion.translations.data(), {motion.frame_count, t, 3},
                                      {t * 12, 12, 4}, KeepMotion(d.motion));
          },
          "float32 (frames, translated joints, 3), read-only: the raw position channel values "
          "of each joint in skeleton.translated_joints.")
      .def_property_readonly(
          "root",
          [](const MotionData& d) {
            const Motion& motion = *d.motion;
            py::array_t<float> root({py::ssize_t{motion.frame_count}, py::ssize_t{3}});
            auto out = root.mutable_unchecked<2>();
            for (uint32_t f = 0; f < motion.frame_count; ++f) {
              Vec3 p = motion.RootPosition(f);
              out(f, 0) = p.x;
              out(f, 1) = p.y;
              out(f, 2) = p.z;
            }
            return root;
          },
          "float32 (frames, 3): the root position (a copy; zeros without root position "
          "channels).")
      .def_readonly("warnings", &MotionData::warnings,
                    "Non-fatal findings of the reader, each 'file:line:col: message'.")
      .def("__len__", [](const MotionData& d) { return d.motion->frame_count; })
      .def("__repr__", [](const MotionData& d) {
        return "<mocapdb.MotionData: " + std::to_string(d.motion->frame_count) + " frames x " +
               std::to_string(d.motion->joint_count()) + " joints>";
      });

  m.def("read_bvh", &ReadBvh, py::arg("path"),
        "Reads and parses a BVH file. Errors are InvalidArgumentError 'file:line:col: message' "
        "or IOError. Releases the GIL.");
  m.def("write_bvh", &WriteBvh, py::arg("path"), py::arg("motion"), py::arg("frames") = py::none(),
        "Writes `motion` (a MotionData or a stored Motion) or a frame slice of it as BVH in "
        "its skeleton's channel layout, atomically (a temporary file, then rename). Releases "
        "the GIL.");
}

}  // namespace mocapdb::python
