// The owner of an open Database on the Python side, and the arrays that borrow from it.
#include "python/binding.h"

namespace mocapdb::python {

const PhaseIndex& SharedDatabase::Index() const {
  if (!phase_index) phase_index = ValueOrThrow(PhaseIndex::Open(*db));
  return *phase_index;
}

void SharedDatabase::ForgetCommittedState() const {
  phase_index.reset();
  std::lock_guard guard(strided_lock);
  strided.clear();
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

const Database& Open(const DatabaseHandle& handle) {
  if (!handle || !handle->db) throw StatusError(Status::InvalidArgument("the database is closed"));
  return *handle->db;
}

}  // namespace mocapdb::python
