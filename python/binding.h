// The pieces of the mocapdb Python module shared between its files: the object
// that owns an open Database for Python, the conversion of Status into Python
// exceptions, and the registration functions module.cc calls.
//
// Ownership: a Python Database, every Motion taken from it, every lazy query
// iterator and every numpy array that views the map hold a
// std::shared_ptr<SharedDatabase> ("del db" and then reading an old array is
// safe). What keeps the mapped bytes is the committed state they belong to
// (database_snapshot.h): a Motion's MotionRef holds it, a view array's base
// holds that MotionRef, and a phase index (so a lazy iterator's cursor) holds
// its own; refresh() frees states that none of them holds.
//
// A catalog (spec/catalog.md) is opened by the same mocapdb.open into a
// SharedDatabase whose `catalog` is set and `db` empty: the phase and pose
// indexes are the catalog's, and everything read from one motion goes through
// the handle of the shard holding it (HandleFor), which keeps the catalog.
//
// Locking: the C++ Database allows any number of concurrent reads but no read
// during a write (Put, Commit). Calls that release the GIL take `lock` (shared
// for reads, exclusive for writes) only after releasing the GIL, so a thread
// waiting for the lock never holds the GIL that the lock's holder needs.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mocapdb/catalog.h"
#include "mocapdb/database.h"
#include "mocapdb/motion_store.h"
#include "mocapdb/phase_index.h"
#include "mocapdb/pose_index.h"
#include "mocapdb/status.h"

namespace mocapdb::python {

namespace py = pybind11;

// Carries a non-ok Status to the exception translator (errors.cc), which
// raises the mocapdb.Error subclass of its code with the same message.
class StatusError : public std::exception {
 public:
  explicit StatusError(Status status) : status_(std::move(status)), text_(status_.message()) {}
  const Status& status() const { return status_; }
  const char* what() const noexcept override { return text_.c_str(); }

 private:
  Status status_;
  std::string text_;
};

// A file the caller named does not exist: raised as mocapdb.FileNotFoundError,
// a mocapdb.Error that is also Python's FileNotFoundError (errno ENOENT,
// `filename` set), as open() would raise.
class MissingFileError : public StatusError {
 public:
  explicit MissingFileError(std::string path)
      : StatusError(Status::NotFound(path + ": no such file or directory")),
        path_(std::move(path)) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

inline void ThrowIfError(const Status& status) {
  if (!status.ok()) throw StatusError(status);
}
template <typename T>
T ValueOrThrow(Result<T> result) {
  if (!result.ok()) throw StatusError(result.status());
  return std::move(result).value();
}

struct SharedDatabase {
  std::unique_ptr<Database> db;  // a database mocapdb.open opened; empty for a catalog
  // A catalog, or (with `shard`) one of its shards: read-only, never refreshed.
  std::shared_ptr<const Catalog> catalog;
  std::shared_ptr<const Database> shard;
  // The handle of each shard of `catalog`, made on first use under `derived_lock`.
  mutable std::vector<std::shared_ptr<SharedDatabase>> shard_handles;
  mutable std::shared_mutex lock;
  // The phase index and the pose index, each opened on first use and dropped
  // by every commit and refresh (they borrow sections of the committed state).
  // Opened under `lock` held shared, by any reader thread, so `derived_lock`
  // serializes the opening; dropped under `lock` held exclusively.
  mutable std::mutex derived_lock;
  mutable std::optional<PhaseIndex> phase_index;
  mutable std::unique_ptr<PoseIndex> pose_index;

  // Whether each motion looked at gives one strided rotations view, and where
  // (motion_binding.cc), by key: deciding takes a view of every joint, which
  // would cost more than the rest of `db[key].rotations`. Valid for the
  // committed state this object reads; cleared by every commit and refresh.
  struct StridedRotations {
    MotionRef motion;             // the stored version the plan was made from
    const void* first = nullptr;  // joint 0, frame 0; nullptr: no strided view
    py::ssize_t joint_stride = 0;
  };
  static constexpr size_t kMaxStridedEntries = 4096;  // then cleared and refilled
  mutable std::mutex strided_lock;
  mutable std::unordered_map<std::string, StridedRotations> strided;

  // The phase index of the committed state. REQUIRES: `lock` held (shared or exclusive).
  const PhaseIndex& Index() const;
  // The pose index (PoseIndex::Open: every motion's stored features) of the
  // committed state; NotFoundError when the database has no features.
  // REQUIRES: `lock` held (shared or exclusive).
  const PoseIndex& Poses() const;
  // Drops what was derived from the committed state. REQUIRES: `lock` held exclusively.
  void ForgetCommittedState() const;
  // The database that holds `key`: this one, or the catalog's shard (NotFoundError if none).
  const Database& DatabaseOf(std::string_view key) const;
  // A MotionStore reading from this database or, for a catalog, from every shard.
  std::unique_ptr<MotionStore> NewMotionStore() const;
};
using DatabaseHandle = std::shared_ptr<SharedDatabase>;

// A capsule that keeps `owner` and the state `held` reads alive; the `base` of
// every array viewing the map through `held`.
py::capsule KeepAlive(DatabaseHandle owner, MotionRef held);
// A float32 array over `data` with the given shape and strides (bytes) that
// keeps `base` alive and is not writable.
py::array ReadOnlyFloatArray(const void* data, std::vector<py::ssize_t> shape,
                             std::vector<py::ssize_t> strides, py::handle base);
// A fresh float32 array of `shape`, C-contiguous, aligned for Quat (numpy's
// allocator gives 16 bytes on 64-bit glibc; checked, not assumed).
py::array_t<float> NewFloatArray(std::vector<py::ssize_t> shape);
// `out` (the argument called `name`) as a destination of `shape`: a writable,
// C-contiguous, 16-byte aligned float32 array of exactly that shape, or
// TypeError/ValueError naming the argument.
py::array_t<float> CheckedFloatOut(const py::object& out, const std::vector<py::ssize_t>& shape,
                                   const char* name = "out");
// The value of an integer argument: a Python int or anything with __index__
// (numpy's integers). TypeError naming `name` for anything else (1.5, "3");
// nullopt when it does not fit a long long (2**64), for the caller's range error.
std::optional<long long> IntegerArgument(py::handle value, const std::string& name);
// Clears the array's WRITEABLE flag (for arrays over memory that must not change).
void MakeReadOnly(py::array& array);
// The database of a handle that close() may have emptied: Error if closed,
// InvalidArgument for a catalog's own handle (read a motion through HandleFor).
const Database& Open(const DatabaseHandle& handle);
// The handle to read motion `key` through: `handle` itself for a database, the
// handle of the shard holding `key` for a catalog. Error if closed.
DatabaseHandle HandleFor(const DatabaseHandle& handle, std::string_view key);

// The live handle of a mocapdb.Database object (Error when closed).
DatabaseHandle HandleOf(const py::object& database);

void RegisterErrors(py::module_& m);
void BindSkeleton(py::module_& m);
void BindBvh(py::module_& m);
void BindMotion(py::module_& m);
void BindDatabase(py::module_& m);
void BindQuery(py::module_& m);
void BindSelect(py::module_& m);
void BindSample(py::module_& m);
void BindMatch(py::module_& m);
void BindImport(py::module_& m);
void BindPhases(py::module_& m);
void BindSlice(py::module_& m);

}  // namespace mocapdb::python
