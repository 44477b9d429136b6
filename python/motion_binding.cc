// mocapdb.Motion: one stored motion as numpy arrays, viewed in the map where
// the layout allows and copied (verified) where it does not.
//
// What `rotations` gives, by layout (uncompressed motions):
//   one frame block (FullAccess, or ByFrame:P / ByJointAndFrame:P with P >= frames),
//   no constant joint, and joint columns equally spaced in the map
//     -> one strided read-only view (frames, joints, 4): strides (16, column spacing, 4);
//   otherwise (a constant joint is stored once; ByJoint places each joint's column in
//   its own fragment; several frame blocks break the frame stride; compression)
//     -> a verified read-only copy, frame-major.
// `joint_rotations(j)` is a view (frames, 4) whenever the motion has one frame block
// and is uncompressed (stride 0 over frames for a constant joint), a copy otherwise.
#include "python/motion_binding.h"

#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "python/interchange_binding.h"
#include "python/skeleton_binding.h"

namespace mocapdb::python {
namespace {

constexpr py::ssize_t kQuatBytes = sizeof(Quat);
constexpr py::ssize_t kFloatBytes = sizeof(float);

Status GetLocked(const StoredMotion& motion, const GetRequest& request, const PoseBuffer& out) {
  py::gil_scoped_release release;
  std::shared_lock lock(motion.owner->lock);
  return Open(motion.owner).Get(motion.ref, request, out);
}

py::array CopyRotations(const StoredMotion& motion, FrameRange frames,
                        const std::vector<uint32_t>& joints, PoseOrder order, bool verify,
                        const py::object& out = py::none()) {
  py::ssize_t f = frames.size();
  py::ssize_t k = static_cast<py::ssize_t>(joints.size());
  std::vector<py::ssize_t> shape = order == PoseOrder::kFrameMajor
                                       ? std::vector<py::ssize_t>{f, k, 4}
                                       : std::vector<py::ssize_t>{k, f, 4};
  py::array_t<float> array = out.is_none() ? NewFloatArray(shape) : CheckedFloatOut(out, shape);
  GetRequest request;
  request.frames = frames;
  request.joints = joints;
  request.order = order;
  request.verify_checksums = verify;
  std::span<Quat> rotations(reinterpret_cast<Quat*>(array.mutable_data()), size_t(f) * size_t(k));
  ThrowIfError(GetLocked(motion, request, {rotations, {}, {}}));
  return array;
}

std::vector<uint32_t> AllJoints(uint32_t count) {
  std::vector<uint32_t> joints(count);
  for (uint32_t j = 0; j < count; ++j) joints[j] = j;
  return joints;
}

std::shared_ptr<const Skeleton> SkeletonOf(const StoredMotion& motion) {
  std::shared_lock lock(motion.owner->lock);
  return ValueOrThrow(Open(motion.owner).GetSkeleton(motion.ref));
}

// The views of every joint over every frame, or nullopt when the layout gives none.
std::optional<std::vector<RotationView>> JointViews(const StoredMotion& motion) {
  const MotionRef& ref = motion.ref;
  if (ref.layout().compression != Compression::kNone || ref.frame_count() == 0) return std::nullopt;
  std::shared_lock lock(motion.owner->lock);
  std::vector<RotationView> views;
  views.reserve(ref.joint_count());
  for (uint32_t j = 0; j < ref.joint_count(); ++j) {
    views.push_back(ValueOrThrow(Open(motion.owner).Rotations(ref, j, {0, ref.frame_count()})));
    if (views.back().ContiguousFrom(0) != ref.frame_count()) return std::nullopt;
  }
  return views;
}

// The spacing of equally spaced, varying joint columns, or nullopt.
std::optional<py::ssize_t> ColumnSpacing(const std::vector<RotationView>& views) {
  for (const RotationView& view : views) {
    if (view.constant()) return std::nullopt;
  }
  if (views.size() == 1) return kQuatBytes;
  auto address = [&](size_t j) { return reinterpret_cast<const char*>(views[j].Pointer(0)); };
  py::ssize_t spacing = address(1) - address(0);
  for (size_t j = 2; j < views.size(); ++j) {
    if (address(j) - address(j - 1) != spacing) return std::nullopt;
  }
  return spacing;
}

// Where the motion's rotations lie as one strided array, decided once per
// stored version (SharedDatabase::strided): a plan made from another version
// of the key (a Motion taken before a refresh) points into another state.
SharedDatabase::StridedRotations StridedPlan(const StoredMotion& motion) {
  const SharedDatabase& shared = *motion.owner;
  {
    std::lock_guard guard(shared.strided_lock);
    auto found = shared.strided.find(motion.key);
    if (found != shared.strided.end() && found->second.motion.SameEntry(motion.ref)) {
      return found->second;
    }
  }
  SharedDatabase::StridedRotations plan;
  plan.motion = motion.ref;
  if (auto views = JointViews(motion)) {
    if (auto spacing = ColumnSpacing(*views)) {
      plan.first = (*views)[0].Pointer(0);
      plan.joint_stride = *spacing;
    }
  }
  std::lock_guard guard(shared.strided_lock);
  if (shared.strided.size() >= SharedDatabase::kMaxStridedEntries) shared.strided.clear();
  shared.strided.insert_or_assign(motion.key, plan);
  return plan;
}

py::object Rotations(const StoredMotion& motion) {
  const MotionRef& ref = motion.ref;
  SharedDatabase::StridedRotations plan = StridedPlan(motion);
  if (plan.first != nullptr) {
    return ReadOnlyFloatArray(plan.first, {ref.frame_count(), ref.joint_count(), 4},
                              {kQuatBytes, plan.joint_stride, kFloatBytes},
                              KeepAlive(motion.owner, ref));
  }
  py::array copy = CopyRotations(motion, {0, ref.frame_count()}, AllJoints(ref.joint_count()),
                                 PoseOrder::kFrameMajor, true);
  MakeReadOnly(copy);
  return copy;
}

py::object JointRotations(const StoredMotion& motion, long long joint) {
  const MotionRef& ref = motion.ref;
  if (joint < 0 || joint >= ref.joint_count()) {
    throw py::index_error("joint " + std::to_string(joint) + " out of range (" +
                          std::to_string(ref.joint_count()) + " joints)");
  }
  uint32_t j = static_cast<uint32_t>(joint);
  if (ref.layout().compression == Compression::kNone && ref.frame_count() > 0) {
    std::shared_lock lock(motion.owner->lock);
    RotationView view = ValueOrThrow(Open(motion.owner).Rotations(ref, j, {0, ref.frame_count()}));
    if (view.ContiguousFrom(0) == ref.frame_count()) {
      return ReadOnlyFloatArray(view.Pointer(0), {ref.frame_count(), 4},
                                {view.element_stride(), kFloatBytes}, KeepAlive(motion.owner, ref));
    }
  }
  py::array copy = CopyRotations(motion, {0, ref.frame_count()}, {j}, PoseOrder::kJointMajor, true);
  copy = copy.attr("reshape")(ref.frame_count(), 4);
  MakeReadOnly(copy);
  return copy;
}

// Root positions (frames, 3): a view of translation slot 0 when joint 0 has
// position channels and the layout allows; zeros when it has none.
py::object Root(const StoredMotion& motion) {
  const MotionRef& ref = motion.ref;
  std::shared_ptr<const Skeleton> skeleton = SkeletonOf(motion);
  if (skeleton->joint(0).translation_slot == 0 && ref.layout().compression == Compression::kNone &&
      ref.frame_count() > 0) {
    std::shared_lock lock(motion.owner->lock);
    PositionView view =
        ValueOrThrow(Open(motion.owner).Translations(ref, 0, {0, ref.frame_count()}));
    if (view.ContiguousFrom(0) == ref.frame_count()) {
      return ReadOnlyFloatArray(view.Pointer(0), {ref.frame_count(), 3},
                                {view.element_stride(), kFloatBytes}, KeepAlive(motion.owner, ref));
    }
  }
  py::array_t<float> root = NewFloatArray({ref.frame_count(), 3});
  GetRequest request;
  request.frames = {0, ref.frame_count()};
  std::span<Vec3> positions(reinterpret_cast<Vec3*>(root.mutable_data()), ref.frame_count());
  ThrowIfError(GetLocked(motion, request, {{}, positions, {}}));
  py::array result = std::move(root);
  MakeReadOnly(result);
  return result;
}

}  // namespace

StoredMotion FindMotion(const DatabaseHandle& handle, const std::string& key) {
  const DatabaseHandle owner = HandleFor(handle, key);
  std::shared_lock lock(owner->lock);
  MotionRef ref = ValueOrThrow(Open(owner).Find(key));
  return StoredMotion{owner, ref, key};
}

Motion ReadStoredMotion(const StoredMotion& motion, FrameRange frames) {
  py::gil_scoped_release release;
  std::shared_lock lock(motion.owner->lock);
  return ValueOrThrow(Open(motion.owner).ReadMotion(motion.ref, frames));
}

FrameRange FramesOf(const py::object& frames, uint32_t count) {
  if (frames.is_none()) return {0, count};
  if (!py::isinstance<py::slice>(frames)) throw py::type_error("frames: expected a slice");
  py::ssize_t start = 0, stop = 0, step = 0, length = 0;
  if (!frames.cast<py::slice>().compute(count, &start, &stop, &step, &length)) {
    throw py::error_already_set();
  }
  if (step != 1) throw py::value_error("frames: only a step of 1 is supported");
  if (length <= 0) return {static_cast<uint32_t>(start), static_cast<uint32_t>(start)};
  return {static_cast<uint32_t>(start), static_cast<uint32_t>(stop)};
}

void BindMotion(py::module_& m) {
  py::class_<StoredMotion>(
      m, "Motion",
      "A motion stored in a Database (db[key]). Keeps the database alive; its arrays are "
      "read-only views into the map where the layout allows (see `rotations`), and keep the "
      "database alive too.")
      .def_readonly("key", &StoredMotion::key, "The motion's key.")
      .def_property_readonly(
          "frame_count", [](const StoredMotion& s) { return s.ref.frame_count(); },
          "Number of frames.")
      .def_property_readonly(
          "joint_count", [](const StoredMotion& s) { return s.ref.joint_count(); },
          "Number of joints.")
      .def_property_readonly(
          "frame_time", [](const StoredMotion& s) { return s.ref.frame_time(); },
          "Seconds per frame, as in the BVH file (may be 0).")
      .def_property_readonly(
          "layout", [](const StoredMotion& s) { return LayoutName(s.ref.layout()); },
          "The storage layout: 'full', 'frame:P', 'joint', 'joint-frame:P', with '+zstd:L' "
          "when compressed or '+lossy' when lossy-coded.")
      .def_property_readonly(
          "lossy",
          [](const StoredMotion& s) -> py::object {
            std::optional<LossyErrorInfo> info;
            {
              std::shared_lock lock(s.owner->lock);
              info = ValueOrThrow(Open(s.owner).LossyError(s.ref));
            }
            if (!info) return py::none();
            py::dict out;
            out["bound"] = info->bound;
            out["shell"] = info->shell;
            out["max_error"] = info->max_error;
            out["p99_error"] = info->p99_error;
            out["metres_per_unit"] = std::isnan(info->metres_per_unit)
                                         ? py::object(py::none())
                                         : py::object(py::float_(info->metres_per_unit));
            out["inherited"] = info->inherited;
            return out;
          },
          "None for a motion stored exactly; for a lossy one (spec/format.md 3.4.2) a dict: "
          "bound, shell, max_error, p99_error (skeleton units: no virtual vertex at `shell` "
          "from a joint moved farther than max_error), metres_per_unit (None when unknown), "
          "inherited. Its arrays are then decoded copies, never views.")
      .def_property_readonly(
          "skeleton", [](const StoredMotion& s) { return PySkeleton{SkeletonOf(s)}; },
          "The motion's Skeleton (shared by every motion with an equal one).")
      .def_property_readonly(
          "rotations", &Rotations,
          "float32 (frames, joints, 4) rotations as w, x, y, z unit quaternions (w >= 0), "
          "read-only. A strided view into the map when the motion is uncompressed, has one "
          "frame block (FullAccess, or P >= frames), no constant joint and equally spaced "
          "columns; otherwise a verified copy. `rotations_is_view` says which.")
      .def_property_readonly(
          "rotations_is_view",
          [](const StoredMotion& s) { return StridedPlan(s).first != nullptr; },
          "True when `rotations` is a view into the map rather than a copy.")
      .def("joint_rotations", &JointRotations, py::arg("joint"),
           "float32 (frames, 4), read-only: one joint's rotations. A view into the map for any "
           "uncompressed motion with one frame block (stride 0 over frames for a joint stored "
           "once because it never changes); a verified copy otherwise.")
      .def_property_readonly("root", &Root,
                             "float32 (frames, 3), read-only: the root position (joint 0's "
                             "position channels; zeros when it has none). A view when the layout "
                             "allows, as for joint_rotations.")
      .def(
          "get",
          [](const StoredMotion& s, const py::object& frames, const py::object& joints, bool verify,
             const std::string& order, const py::object& out) {
            if (order != "frame" && order != "joint") {
              throw py::value_error("order: expected 'frame' or 'joint', not '" + order + "'");
            }
            std::vector<uint32_t> indices = joints.is_none() ? AllJoints(s.ref.joint_count())
                                                             : JointIndices(*SkeletonOf(s), joints);
            return CopyRotations(s, FramesOf(frames, s.ref.frame_count()), indices,
                                 order == "frame" ? PoseOrder::kFrameMajor : PoseOrder::kJointMajor,
                                 verify, out);
          },
          py::arg("frames") = py::none(), py::arg("joints") = py::none(), py::arg("verify") = true,
          py::arg("order") = "frame", py::arg("out") = py::none(),
          "A writable copy of the rotations of `frames` (a slice, step 1) and `joints` (indices "
          "or names, in the order wanted): (frames, joints, 4) for order='frame', (joints, "
          "frames, 4) for order='joint' (the file's order, the fastest). With verify=True every "
          "stripe read is checked against its checksum first (CorruptionError on damage). "
          "out: an existing float32 array of that shape (C-contiguous, 16-byte aligned) to "
          "write into instead of a new one; it is returned. Releases the GIL.")
      .def(
          "get_root",
          [](const StoredMotion& s, const py::object& frames, bool verify) {
            FrameRange range = FramesOf(frames, s.ref.frame_count());
            py::array_t<float> root = NewFloatArray({range.size(), 3});
            GetRequest request;
            request.frames = range;
            request.verify_checksums = verify;
            std::span<Vec3> positions(reinterpret_cast<Vec3*>(root.mutable_data()), range.size());
            ThrowIfError(GetLocked(s, request, {{}, positions, {}}));
            return root;
          },
          py::arg("frames") = py::none(), py::arg("verify") = true,
          "A writable copy (frames, 3) of the root positions of `frames`, verified.")
      .def(
          "read",
          [](const StoredMotion& s, const py::object& frames) {
            Motion motion = ReadStoredMotion(s, FramesOf(frames, s.ref.frame_count()));
            return MotionData{std::make_shared<const Motion>(std::move(motion)), {}};
          },
          py::arg("frames") = py::none(),
          "The frames (a slice) as an in-memory MotionData (verified copy; for write_bvh).")
      .def("__len__", [](const StoredMotion& s) { return s.ref.frame_count(); })
      .def("__repr__", [](const StoredMotion& s) {
        return "<mocapdb.Motion '" + s.key + "': " + std::to_string(s.ref.frame_count()) +
               " frames x " + std::to_string(s.ref.joint_count()) + " joints, " +
               LayoutName(s.ref.layout()) + ">";
      });
  // Files out and world positions, on Motion and MotionData (bound by BindBvh before this).
  BindInterchange(m);
}

}  // namespace mocapdb::python
