// The owner of an open Database on the Python side, and the arrays that borrow from it.
#include <cstdint>
#include <string>

#include "mocapdb/quaternion.h"
#include "python/binding.h"

namespace mocapdb::python {

const PhaseIndex& SharedDatabase::Index() const {
  std::lock_guard guard(derived_lock);
  if (!phase_index) {
    phase_index = ValueOrThrow(catalog ? catalog->OpenPhaseIndex() : PhaseIndex::Open(*db));
  }
  return *phase_index;
}

const PoseIndex& SharedDatabase::Poses() const {
  std::lock_guard guard(derived_lock);
  if (!pose_index) {
    pose_index = ValueOrThrow(catalog ? catalog->OpenPoseIndex() : PoseIndex::Open(*db));
  }
  return *pose_index;
}

void SharedDatabase::ForgetCommittedState() const {
  {
    std::lock_guard guard(derived_lock);
    phase_index.reset();
    pose_index.reset();
  }
  std::lock_guard guard(strided_lock);
  strided.clear();
}

const Database& SharedDatabase::DatabaseOf(std::string_view key) const {
  if (!catalog) return *db;
  return catalog->shard(ValueOrThrow(catalog->ShardOf(key)));
}

std::unique_ptr<MotionStore> SharedDatabase::NewMotionStore() const {
  if (catalog) return std::make_unique<CatalogMotionStore>(*catalog);
  return std::make_unique<DatabaseMotionStore>(*db);
}

DatabaseHandle HandleFor(const DatabaseHandle& handle, std::string_view key) {
  if (!handle) throw StatusError(Status::InvalidArgument("the database is closed"));
  if (!handle->catalog || handle->shard) return handle;
  const size_t shard = ValueOrThrow(handle->catalog->ShardOf(key));
  std::lock_guard guard(handle->derived_lock);
  if (handle->shard_handles.empty()) handle->shard_handles.resize(handle->catalog->shard_count());
  DatabaseHandle& made = handle->shard_handles[shard];
  if (!made) {
    made = std::make_shared<SharedDatabase>();
    made->catalog = handle->catalog;
    made->shard = handle->catalog->shared_shard(shard);
  }
  return made;
}

namespace {

struct ViewOwner {
  DatabaseHandle database;
  MotionRef state;  // holds the committed state (and so the mapping) the array reads
};

}  // namespace

py::capsule KeepAlive(DatabaseHandle owner, MotionRef held) {
  auto* kept = new ViewOwner{std::move(owner), std::move(held)};
  return py::capsule(kept, [](void* pointer) { delete static_cast<ViewOwner*>(pointer); });
}

void MakeReadOnly(py::array& array) {
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
}

py::array ReadOnlyFloatArray(const void* data, std::vector<py::ssize_t> shape,
                             std::vector<py::ssize_t> strides, py::handle base) {
  py::array array(py::dtype::of<float>(), std::move(shape), std::move(strides), data, base);
  MakeReadOnly(array);
  return array;
}

py::array_t<float> NewFloatArray(std::vector<py::ssize_t> shape) {
  py::array_t<float> array(shape);
  if (reinterpret_cast<uintptr_t>(array.data()) % alignof(Quat) != 0) {
    throw StatusError(Status::NotSupported("numpy returned a buffer not aligned to 16 bytes"));
  }
  return array;
}

py::array_t<float> CheckedFloatOut(const py::object& out, const std::vector<py::ssize_t>& shape,
                                   const char* name) {
  const std::string what(name);
  if (!py::isinstance<py::array_t<float>>(out))
    throw py::type_error(what + ": expected a float32 array");
  py::array_t<float> array = out.cast<py::array_t<float>>();
  std::vector<py::ssize_t> actual(array.shape(), array.shape() + array.ndim());
  if (actual != shape) {
    std::string expected;
    for (py::ssize_t n : shape) {
      if (!expected.empty()) expected += ", ";
      expected += std::to_string(n);
    }
    throw py::value_error(what + ": wrong shape, expected (" + expected + ")");
  }
  if (!array.writeable() || !(array.flags() & py::array::c_style) ||
      reinterpret_cast<uintptr_t>(array.data()) % alignof(Quat) != 0) {
    throw py::value_error(what + ": must be writable, C-contiguous and 16-byte aligned");
  }
  return array;
}

std::optional<long long> IntegerArgument(py::handle value, const std::string& name) {
  if (py::isinstance<py::str>(value) || !PyIndex_Check(value.ptr())) {
    throw py::type_error(name + ": expected an int, not " +
                         std::string(py::str(py::type::handle_of(value).attr("__name__"))));
  }
  py::object integer = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
  if (!integer) throw py::error_already_set();
  int overflow = 0;
  const long long result = PyLong_AsLongLongAndOverflow(integer.ptr(), &overflow);
  if (overflow != 0) return std::nullopt;
  if (result == -1 && PyErr_Occurred()) throw py::error_already_set();
  return result;
}

const Database& Open(const DatabaseHandle& handle) {
  if (!handle) throw StatusError(Status::InvalidArgument("the database is closed"));
  if (handle->shard) return *handle->shard;
  if (!handle->db) {
    throw StatusError(Status::InvalidArgument(handle->catalog->path() +
                                              ": a catalog; read a motion through its key"));
  }
  return *handle->db;
}

}  // namespace mocapdb::python
