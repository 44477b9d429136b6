#include "python/interchange_binding.h"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <optional>
#include <string>
#include <variant>

#include "mocapdb/kinematics.h"
#include "mocapdb/motion_files.h"
#include "mocapdb/scene_reader.h"
#include "python/motion_binding.h"
#include "python/skeleton_binding.h"

namespace mocapdb::python {
namespace {

std::vector<uint32_t> JointsOf(const Skeleton& skeleton, const py::object& joints) {
  if (!joints.is_none()) return JointIndices(skeleton, joints);
  std::vector<uint32_t> all(skeleton.joint_count());
  for (uint32_t j = 0; j < all.size(); ++j) all[j] = j;
  return all;
}

py::array_t<float> PositionsArray(FrameRange frames, size_t joints) {
  return NewFloatArray(
      {static_cast<py::ssize_t>(frames.size()), static_cast<py::ssize_t>(joints), 3});
}

std::span<Vec3> AsVec3(py::array_t<float>& array, size_t count) {
  return {reinterpret_cast<Vec3*>(array.mutable_data()), count};
}

py::array StoredPositions(const StoredMotion& s, const py::object& frames,
                          const py::object& joints) {
  std::shared_ptr<const Skeleton> skeleton = [&] {
    std::shared_lock lock(s.owner->lock);
    return ValueOrThrow(Open(s.owner).GetSkeleton(s.ref));
  }();
  const FrameRange range = FramesOf(frames, s.ref.frame_count());
  const std::vector<uint32_t> indices = JointsOf(*skeleton, joints);
  py::array_t<float> out = PositionsArray(range, indices.size());
  std::span<Vec3> positions = AsVec3(out, size_t{range.size()} * indices.size());
  py::gil_scoped_release release;
  std::shared_lock lock(s.owner->lock);
  ThrowIfError(ComputeWorldPoses(Open(s.owner), s.ref, {range, indices}, {positions, {}}));
  return out;
}

py::array DataPositions(const MotionData& d, const py::object& frames, const py::object& joints) {
  const FrameRange range = FramesOf(frames, d.motion->frame_count);
  const std::vector<uint32_t> indices = JointsOf(*d.motion->skeleton, joints);
  py::array_t<float> out = PositionsArray(range, indices.size());
  std::span<Vec3> positions = AsVec3(out, size_t{range.size()} * indices.size());
  py::gil_scoped_release release;
  ThrowIfError(ComputeWorldPoses(*d.motion, {range, indices}, {positions, {}}));
  return out;
}

struct ExportArguments {
  std::optional<std::string> format, unit, csv;
  std::optional<double> scale;
  bool positions = false, mesh = false, force = false;
};

// `database`: the open database's path (never written), or empty.
void Write(const std::filesystem::path& path, const Motion& motion, const std::string& source,
           const std::string& database, const ExportArguments& a) {
  const MotionFileFormat format =
      ValueOrThrow(a.format ? ParseFormatName(*a.format) : FormatOfPath(path.string()));
  MotionFileOptions options;
  options.source = source;
  if (a.unit) options.unit = *a.unit;
  if (a.scale) {
    if (!(*a.scale > 0.0))
      throw py::value_error("scale must be a positive number of metres per unit");
    options.scale = *a.scale;
  }
  if (a.csv) {
    if (*a.csv != "positions" && *a.csv != "rotations") {
      throw py::value_error("csv: expected 'positions' or 'rotations', not '" + *a.csv + "'");
    }
    options.csv = *a.csv == "positions" ? CsvContent::kPositions : CsvContent::kRotations;
  }
  options.positions = a.positions;
  options.mesh = a.mesh;
  py::gil_scoped_release release;
  OutputFileOptions output{.overwrite = a.force, .protected_files = {}};
  if (!database.empty()) output.protected_files.push_back(database);
  ThrowIfError(WriteMotionFile(motion, format, path.string(), options, output));
}

void Export(const std::variant<StoredMotion, MotionData>& source, const std::filesystem::path& path,
            const py::object& frames, const ExportArguments& arguments) {
  if (const auto* stored = std::get_if<StoredMotion>(&source)) {
    Motion motion = ReadStoredMotion(*stored, FramesOf(frames, stored->ref.frame_count()));
    Write(path, motion, stored->key, Open(stored->owner).path(), arguments);
    return;
  }
  const MotionData& data = std::get<MotionData>(source);
  const FrameRange range = FramesOf(frames, data.motion->frame_count);
  const Motion motion = data.motion->Slice(range);
  Write(path, motion, path.stem().string(), "", arguments);
}

MotionData Read(const std::filesystem::path& path, const std::optional<std::string>& name) {
  std::vector<LoadedMotion> motions = [&] {
    py::gil_scoped_release release;
    return ValueOrThrow(ReadAnyMotionFile(path.string()));
  }();
  std::string names;
  for (LoadedMotion& loaded : motions) {
    if ((!name && motions.size() == 1) || (name && loaded.name == *name)) {
      return MotionData{std::make_shared<const Motion>(std::move(loaded.motion)),
                        std::move(loaded.warnings)};
    }
    names += (names.empty() ? "'" : ", '") + loaded.name + "'";
  }
  throw py::key_error(
      path.string() +
      (name ? " has no motion named '" + *name + "'" : " holds several motions; give name=") +
      " (" + names + ")");
}

// The keyword arguments of export and write, in one place.
#define MOCAPDB_EXPORT_KWARGS                                                    \
  py::kw_only(), py::arg("frames") = py::none(), py::arg("format") = py::none(), \
                 py::arg("unit") = py::none(), py::arg("scale") = py::none(),    \
                 py::arg("positions") = false, py::arg("csv") = py::none(),      \
                 py::arg("mesh") = false, py::arg("force") = false

constexpr char kExportDoc[] =
    "Writes the motion (or `frames`, a slice) to `path` in the format of its extension (.bvh, "
    ".gltf with a .bin beside it, .glb, .npz, .csv) or `format`; spec/interchange.md. `unit` "
    "('m', 'cm', 'mm', 'in', 'ft', 'cmu') or `scale` (metres per unit) is the unit rule (glTF "
    "without either: detected from the rest pose); `positions` adds world positions to an npz; "
    "`csv` is 'positions' (default) or 'rotations'; `mesh` adds a skinned box per bone to glTF. "
    "An existing file is replaced only with force=True. Releases the GIL.";

}  // namespace

void BindInterchange(py::module_& m) {
  auto export_method = [](const auto& self, const std::filesystem::path& path,
                          const py::object& frames, std::optional<std::string> format,
                          std::optional<std::string> unit, std::optional<double> scale,
                          bool positions, std::optional<std::string> csv, bool mesh, bool force) {
    Export(self, path, frames, {format, unit, csv, scale, positions, mesh, force});
  };
  constexpr char kPositionsDoc[] =
      "float32 (frames, joints, 3): world joint positions by forward kinematics "
      "(spec/interchange.md 1) of `frames` (a slice, step 1) and `joints` (indices or names, in "
      "the order wanted; default all), in the skeleton's units. Releases the GIL.";
  py::class_<StoredMotion> stored = m.attr("Motion");
  stored
      .def("positions", &StoredPositions, py::arg("frames") = py::none(),
           py::arg("joints") = py::none(), kPositionsDoc)
      .def(
          "export",
          [=](const StoredMotion& s, const std::filesystem::path& path, const py::object& frames,
              std::optional<std::string> format, std::optional<std::string> unit,
              std::optional<double> scale, bool positions, std::optional<std::string> csv,
              bool mesh, bool force) {
            export_method(std::variant<StoredMotion, MotionData>(s), path, frames, format, unit,
                          scale, positions, csv, mesh, force);
          },
          py::arg("path"), MOCAPDB_EXPORT_KWARGS, kExportDoc);
  py::class_<MotionData> data = m.attr("MotionData");
  data.def("positions", &DataPositions, py::arg("frames") = py::none(),
           py::arg("joints") = py::none(), kPositionsDoc)
      .def(
          "export",
          [=](const MotionData& d, const std::filesystem::path& path, const py::object& frames,
              std::optional<std::string> format, std::optional<std::string> unit,
              std::optional<double> scale, bool positions, std::optional<std::string> csv,
              bool mesh, bool force) {
            export_method(std::variant<StoredMotion, MotionData>(d), path, frames, format, unit,
                          scale, positions, csv, mesh, force);
          },
          py::arg("path"), MOCAPDB_EXPORT_KWARGS, kExportDoc);
  m.def(
      "write",
      [=](const std::filesystem::path& path, const std::variant<StoredMotion, MotionData>& motion,
          const py::object& frames, std::optional<std::string> format,
          std::optional<std::string> unit, std::optional<double> scale, bool positions,
          std::optional<std::string> csv, bool mesh, bool force) {
        export_method(motion, path, frames, format, unit, scale, positions, csv, mesh, force);
      },
      py::arg("path"), py::arg("motion"), MOCAPDB_EXPORT_KWARGS,
      "mocapdb.write(path, motion, ...) is motion.export(path, ...) for a Motion or MotionData.");
  m.def("read", &Read, py::arg("path"), py::arg("name") = py::none(),
        "Reads a motion file (the reader chosen by its extension: .bvh) into a MotionData. A "
        "file that holds several motions needs `name`; KeyError lists them.");
}

#undef MOCAPDB_EXPORT_KWARGS

}  // namespace mocapdb::python
