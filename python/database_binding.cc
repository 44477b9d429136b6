// mocapdb.open and mocapdb.Database: keys, lookup, check, refresh; over a
// database or a catalog of them (spec/catalog.md).
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <string>
#include <vector>

#include "python/motion_binding.h"

namespace mocapdb::python {
namespace {

// The Python object: a handle that close() empties. Motions and arrays taken
// from it hold their own handle, so closing never invalidates them.
struct PyDatabase {
  DatabaseHandle handle;

  const DatabaseHandle& Live() const {
    if (!handle) throw StatusError(Status::InvalidArgument("the database is closed"));
    return handle;
  }
};

PyDatabase OpenCatalog(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw MissingFileError(path.string());
  Result<std::unique_ptr<Catalog>> catalog = [&] {
    py::gil_scoped_release release;
    return Catalog::Open(path.string());
  }();
  auto shared = std::make_shared<SharedDatabase>();
  shared->catalog = ValueOrThrow(std::move(catalog));
  return PyDatabase{std::move(shared)};
}

PyDatabase OpenDatabase(const std::filesystem::path& path, bool writable) {
  std::error_code error;
  // A URL is read by HTTP (spec/remote.md): Database::Open says whether it is there.
  const bool url = path.string().starts_with("http://") || path.string().starts_with("https://");
  if (!writable && !url && !std::filesystem::exists(path, error)) {
    throw MissingFileError(path.string());
  }
  if (!url && IsCatalogFile(path.string())) {
    if (writable) {
      throw StatusError(Status::InvalidArgument(path.string() +
                                                ": a catalog opens read-only (write its shards)"));
    }
    return OpenCatalog(path);
  }
  OpenOptions options;
  options.read_only = !writable;
  options.create_if_missing = writable;
  Result<std::unique_ptr<Database>> db = [&] {
    py::gil_scoped_release release;
    return Database::Open(path.string(), options);
  }();
  auto shared = std::make_shared<SharedDatabase>();
  shared->db = ValueOrThrow(std::move(db));
  return PyDatabase{std::move(shared)};
}

std::vector<std::string> Keys(const PyDatabase& self) {
  const DatabaseHandle& handle = self.Live();
  py::gil_scoped_release release;
  std::shared_lock lock(handle->lock);
  return handle->catalog ? handle->catalog->Keys() : handle->db->Keys();
}

bool Contains(const DatabaseHandle& handle, const std::string& key) {
  std::shared_lock lock(handle->lock);
  return handle->catalog ? handle->catalog->Find(key).ok() : handle->db->Find(key).ok();
}

DatabaseStats StatsOf(const DatabaseHandle& handle) {
  std::shared_lock lock(handle->lock);
  return handle->catalog ? handle->catalog->Stats() : handle->db->Stats();
}

const std::string& PathOf(const DatabaseHandle& handle) {
  return handle->catalog ? handle->catalog->path() : handle->db->path();
}

// Every shard's problems, each prefixed with its location, for a catalog.
std::vector<std::string> Check(const DatabaseHandle& handle) {
  std::vector<std::string> problems;
  if (!handle->catalog) {
    handle->db->Check(&problems);
    return problems;
  }
  for (size_t s = 0; s < handle->catalog->shard_count(); ++s) {
    std::vector<std::string> found;
    handle->catalog->shard(s).Check(&found);
    for (const std::string& problem : found) {
      problems.push_back(handle->catalog->entry(s).location + ": " + problem);
    }
  }
  return problems;
}

}  // namespace

void BindDatabase(py::module_& m) {
  py::class_<PyDatabase>(
      m, "Database",
      "An open mocapdb database (mocapdb.open). A mapping from key to Motion. Reads see the "
      "state committed when it was opened or last refreshed/committed. Thread-safe: calls that "
      "read may run from many threads; writes (import_bvh, annotate) exclude them.")
      .def_property_readonly(
          "path", [](const PyDatabase& self) { return PathOf(self.Live()); },
          "The file's path (the catalog file's for a catalog).")
      .def_property_readonly(
          "writable",
          [](const PyDatabase& self) {
            const DatabaseHandle& handle = self.Live();
            return !handle->catalog && !handle->db->read_only();
          },
          "True when opened with writable=True (never for a catalog).")
      .def_property_readonly(
          "shards",
          [](const PyDatabase& self) {
            const DatabaseHandle& handle = self.Live();
            std::vector<std::string> locations;
            for (size_t s = 0; handle->catalog && s < handle->catalog->shard_count(); ++s) {
              locations.push_back(handle->catalog->entry(s).location);
            }
            return locations;
          },
          "For a catalog, the locations it lists, in its order; empty for a database.")
      .def("keys", &Keys, "Every key, sorted.")
      .def("__iter__", [](const PyDatabase& self) { return py::iter(py::cast(Keys(self))); })
      .def("__len__", [](const PyDatabase& self) { return StatsOf(self.Live()).motion_count; })
      .def(
          "__contains__",
          [](const PyDatabase& self, const py::object& key) {
            if (!py::isinstance<py::str>(key)) return false;
            return Contains(self.Live(), key.cast<std::string>());
          },
          py::arg("key"))
      .def(
          "__getitem__",
          [](const PyDatabase& self, const std::string& key) {
            return FindMotion(self.Live(), key);
          },
          py::arg("key"), "The Motion stored under `key` (NotFoundError, a KeyError, if none).")
      .def(
          "get",
          [](const PyDatabase& self, const std::string& key, const py::object& fallback) {
            const DatabaseHandle& handle = self.Live();
            if (!Contains(handle, key)) return fallback;
            return py::cast(FindMotion(handle, key));
          },
          py::arg("key"), py::arg("default") = py::none(),
          "The Motion under `key`, or `default` when there is none.")
      .def(
          "stats",
          [](const PyDatabase& self) {
            DatabaseStats stats = StatsOf(self.Live());
            py::dict out;
            out["motion_count"] = stats.motion_count;
            out["skeleton_count"] = stats.skeleton_count;
            out["fragment_count"] = stats.fragment_count;
            out["file_bytes"] = stats.file_bytes;
            out["live_bytes"] = stats.live_bytes;
            out["generation"] = stats.generation;
            return out;
          },
          "Counts and sizes of the committed state, as a dict (summed over a catalog's shards).")
      .def(
          "check",
          [](const PyDatabase& self) {
            const DatabaseHandle& handle = self.Live();
            py::gil_scoped_release release;
            std::shared_lock lock(handle->lock);
            return Check(handle);
          },
          "Verifies every checksum of the committed state; returns the problems found (empty "
          "when intact), each naming the offset and structure. Releases the GIL.")
      .def(
          "refresh",
          [](const PyDatabase& self) {
            const DatabaseHandle& handle = self.Live();
            if (handle->catalog) {
              throw StatusError(
                  Status::NotSupported(handle->catalog->path() +
                                       ": a catalog reads its shards as opened; open it again"));
            }
            py::gil_scoped_release release;
            std::unique_lock lock(handle->lock);
            handle->ForgetCommittedState();
            ThrowIfError(handle->db->Refresh());
          },
          "Moves to the latest committed state (another process may have written). Motions and "
          "arrays taken before stay valid.")
      .def(
          "close", [](PyDatabase& self) { self.handle.reset(); },
          "Drops this object's hold on the database. Motions and arrays taken from it stay "
          "valid (they hold it); the file is unmapped when the last of them goes.")
      .def("__enter__", [](PyDatabase& self) -> PyDatabase& { return self; })
      .def("__exit__", [](PyDatabase& self, const py::args&) { self.handle.reset(); })
      .def("__repr__", [](const PyDatabase& self) {
        if (!self.handle) return std::string("<mocapdb.Database (closed)>");
        if (self.handle->catalog) {
          return "<mocapdb.Database catalog '" + self.handle->catalog->path() + "' of " +
                 std::to_string(self.handle->catalog->shard_count()) + " databases>";
        }
        return "<mocapdb.Database '" + self.handle->db->path() + "'>";
      });

  m.def("open", &OpenDatabase, py::arg("path"), py::arg("writable") = false,
        "Opens the database at `path`, mapped read-only; writable=True opens it for "
        "import_bvh/annotate (created if missing; one writer per file, BusyError otherwise). "
        "Corrupt or foreign files raise CorruptionError naming the offset and structure. A "
        "catalog file (spec/catalog.md) opens as a read-only Database over all its shards, "
        "with the same read methods.");
  m.def("open_catalog", &OpenCatalog, py::arg("path"),
        "Opens the catalog file at `path` (spec/catalog.md): a read-only Database over every "
        "database it lists, answering as one database holding all their motions. "
        "InvalidArgumentError naming the catalog and line for a bad catalog or shard.");
}

// For the other binding files: the handle of a mocapdb.Database argument.
DatabaseHandle HandleOf(const py::object& database) {
  return database.cast<const PyDatabase&>().Live();
}

}  // namespace mocapdb::python
