// mocapdb.import_bvh and mocapdb.annotate: BVH files and ELAN/ANVIL annotations into a
// writable database, with a progress callback.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mocapdb/annotation_import.h"
#include "mocapdb/bvh_reader.h"
#include "mocapdb/input_files.h"
#include "mocapdb/motion_keys.h"
#include "python/binding.h"
// Not public yet: staging a motion's pose features beside it (as `mocapdb import` does).
#include "mocapdb/feature_store.h"

namespace mocapdb::python {
namespace {

constexpr std::string_view kBvhExtensions[] = {".bvh"};
constexpr std::string_view kAnnotationExtensions[] = {".eaf", ".anvil"};

// Motions are committed in batches so that memory stays bounded and an error
// loses nothing committed before it.
constexpr size_t kBatchFiles = 256;

// `paths` (a str, a PathLike or a list of them) as the command's arguments.
std::vector<std::string> PathArguments(const py::object& paths) {
  py::object fspath = py::module_::import("os").attr("fspath");
  std::vector<std::string> names;
  if (py::isinstance<py::str>(paths) ||
      py::isinstance(paths, py::module_::import("os").attr("PathLike"))) {
    names.push_back(py::str(fspath(paths)));
  } else {
    for (py::handle item : paths) names.push_back(py::str(fspath(item)));
  }
  return names;
}

// The files of `paths` with their keys, by the rule of `mocapdb import`
// (spec/keys.md: a path key under a directory, the stem of a file named
// directly, unless key_from says otherwise). A missing path, an unreadable one
// or two files with one key raise before anything is read or written.
std::vector<InputFile> CollectFiles(const py::object& paths,
                                    std::span<const std::string_view> extensions,
                                    const std::string& key_from, const std::string& key_prefix) {
  KeyRule rule{.from = ValueOrThrow(ParseKeyFrom(key_from)), .prefix = key_prefix};
  InputSet inputs = CollectInputFiles(PathArguments(paths), extensions, rule);
  for (const InputProblem& problem : inputs.problems) {
    std::error_code error;
    if (!std::filesystem::exists(std::filesystem::symlink_status(problem.path, error))) {
      throw MissingFileError(problem.path);
    }
    throw StatusError(Status::IOError(problem.Message()));
  }
  if (std::vector<std::string> collisions = KeyCollisions(inputs.files); !collisions.empty()) {
    std::string message;
    for (const std::string& collision : collisions) message += collision + "; ";
    throw StatusError(Status::InvalidArgument(
        message + "nothing imported (key_from='path' keys files by their path)"));
  }
  return std::move(inputs.files);
}

Layout LayoutOf(const std::string& mode, const std::string& compress) {
  Layout layout = ValueOrThrow(ParseAccessMode(mode));
  ThrowIfError(ParseCompression(compress, &layout));
  return layout;
}

void Report(const py::object& progress, size_t done, size_t total, const std::string& path) {
  if (!progress.is_none()) progress(done, total, path);
}

// Commits what is staged; on `failure`, after committing, raises it.
void CommitBatch(const DatabaseHandle& handle, const Status& failure = Status::Ok()) {
  {
    py::gil_scoped_release release;
    std::unique_lock lock(handle->lock);
    handle->ForgetCommittedState();
    ThrowIfError(handle->db->Commit());
  }
  ThrowIfError(failure);
}

// The schema features are computed with: the stored one, else the default
// (staged, so that it is committed with the first batch); nullopt without features.
std::optional<FeatureSchema> SchemaForImport(Database* db, bool features) {
  if (!features) return std::nullopt;
  Result<FeatureSchema> stored = LoadFeatureSchema(*db);
  if (stored.ok()) return std::move(stored).value();
  if (!stored.status().IsNotFound()) throw StatusError(stored.status());
  FeatureSchema schema = FeatureSchema::Default();
  ThrowIfError(StageFeatureSchema(db, schema));
  return schema;
}

// Stages `motion` and, with a schema, its features in the same commit. A
// motion whose features cannot be computed is stored without them (and
// without the features of a motion it replaces), as `mocapdb import` does.
Status PutWithFeatures(Database* db, const std::string& key, const Motion& motion,
                       const Layout& layout, bool replace, std::span<const std::string> warnings,
                       const std::optional<FeatureSchema>& schema,
                       std::vector<std::string>* featureless) {
  MOCAPDB_RETURN_IF_ERROR(db->Put(key, motion, layout, replace, warnings));
  if (!schema) return Status::Ok();
  if (StageMotionFeatures(db, key, motion, *schema).ok()) return Status::Ok();
  featureless->push_back(key);
  return DeleteMotionFeatures(db, key);
}

std::vector<std::string> ImportBvh(const py::object& database, const py::object& paths,
                                   const std::string& layout_text, const std::string& compress,
                                   bool replace, bool features, const std::string& key_from,
                                   const std::string& key_prefix, const py::object& progress) {
  DatabaseHandle handle = HandleOf(database);
  if (!handle->db || handle->db->read_only()) {
    throw StatusError(
        Status::InvalidArgument("import_bvh: the database is read-only; open it "
                                "with writable=True"));
  }
  Layout layout = LayoutOf(layout_text, compress);
  const std::vector<InputFile> files = CollectFiles(paths, kBvhExtensions, key_from, key_prefix);
  std::optional<FeatureSchema> schema = [&] {
    py::gil_scoped_release release;
    std::unique_lock lock(handle->lock);
    return SchemaForImport(handle->db.get(), features);
  }();
  std::vector<std::string> featureless;
  std::vector<std::string> keys;
  for (size_t i = 0; i < files.size(); ++i) {
    const std::string& key = files[i].key;
    std::vector<std::string> warnings;
    Status status = [&] {
      py::gil_scoped_release release;
      Result<BvhDocument> parsed = ReadBvhFile(files[i].path.string());
      if (!parsed.ok()) return parsed.status();
      warnings = std::move(parsed->warnings);
      std::unique_lock lock(handle->lock);
      return PutWithFeatures(handle->db.get(), key, parsed->motion, layout, replace, warnings,
                             schema, &featureless);
    }();
    if (!status.ok()) CommitBatch(handle, status);
    keys.push_back(key);
    // Stored with the motion (Motion.warnings) and raised as `mocapdb import` prints them.
    for (const std::string& warning : warnings) {
      if (PyErr_WarnEx(PyExc_UserWarning, warning.c_str(), 1) != 0) {
        CommitBatch(handle);
        throw py::error_already_set();
      }
    }
    if ((i + 1) % kBatchFiles == 0) CommitBatch(handle);
    try {
      Report(progress, i + 1, files.size(), files[i].path.string());
    } catch (py::error_already_set&) {
      CommitBatch(handle);
      throw;
    }
  }
  CommitBatch(handle);
  if (!featureless.empty()) {
    std::string message = std::to_string(featureless.size()) +
                          " motion(s) stored without pose features (too short or no matching "
                          "joints for the schema), first '" +
                          featureless.front() + "'";
    if (PyErr_WarnEx(PyExc_UserWarning, message.c_str(), 1) != 0) throw py::error_already_set();
  }
  return keys;
}

size_t Annotate(const py::object& database, const py::object& paths,
                const std::optional<std::string>& key, const std::string& key_from,
                const std::string& key_prefix, const py::object& progress) {
  DatabaseHandle handle = HandleOf(database);
  if (!handle->db || handle->db->read_only()) {
    throw StatusError(
        Status::InvalidArgument("annotate: the database is read-only; open it "
                                "with writable=True"));
  }
  const std::vector<InputFile> files =
      CollectFiles(paths, kAnnotationExtensions, key_from, key_prefix);
  std::vector<std::pair<std::string, Annotations>> motions;
  for (size_t i = 0; i < files.size(); ++i) {
    Result<Annotations> read = [&] {
      py::gil_scoped_release release;
      return ReadAnnotationFile(files[i].path.string());
    }();
    motions.emplace_back(key.value_or(files[i].key), ValueOrThrow(std::move(read)));
    Report(progress, i + 1, files.size(), files[i].path.string());
  }
  py::gil_scoped_release release;
  std::unique_lock lock(handle->lock);
  handle->ForgetCommittedState();
  ThrowIfError(StagePhases(handle->db.get(), motions));
  ThrowIfError(handle->db->Commit());
  return files.size();
}

}  // namespace

void BindImport(py::module_& m) {
  m.def("import_bvh", &ImportBvh, py::arg("db"), py::arg("paths"), py::kw_only(),
        py::arg("layout") = "full", py::arg("compress") = "none", py::arg("replace") = false,
        py::arg("features") = true, py::arg("key_from") = "auto", py::arg("key_prefix") = "",
        py::arg("progress") = py::none(),
        "Parses BVH files (a path, or a list; directories are searched recursively for *.bvh) "
        "and stores each under the key `mocapdb import` gives it (spec/keys.md): a file under a "
        "directory argument by its path relative to it without the extension ('s01/walk'), a "
        "file named directly by its stem; key_from='stem'|'path' and key_prefix= choose "
        "otherwise. A missing path raises FileNotFoundError and two files with one key raise "
        "InvalidArgumentError naming both, before anything is written. Commits every 256 files "
        "and at the end. layout: 'full', 'frame:P', 'joint', 'joint-frame:P' (or the paper's "
        "names); compress: 'none', 'zstd', 'zstd:L' or 'lossy[:ERROR[:SHELL]]' (spec/format.md "
        "5.3). features=True (the default, as `mocapdb "
        "import`) also stores each motion's pose features (spec/features.md) in the same "
        "commit, for Database.match; a motion whose features cannot be computed is stored "
        "without them. The BVH reader's warnings are stored with the motion and raised as "
        "UserWarning. progress(done, total, path) is called after each file. A file that fails "
        "raises its error (file:line:col), and an exception raised by progress propagates, "
        "after the files before it are committed. Returns the keys stored. Releases the GIL "
        "while parsing.");
  m.def("annotate", &Annotate, py::arg("db"), py::arg("paths"), py::kw_only(),
        py::arg("key") = py::none(), py::arg("key_from") = "auto", py::arg("key_prefix") = "",
        py::arg("progress") = py::none(),
        "Reads ELAN .eaf / ANVIL .anvil files (a path, a list, or directories) into the "
        "compiled phase index, each under the key import_bvh gives its BVH (or `key`), "
        "replacing those motions' phases, and commits once. progress(done, total, path) after "
        "each file. Returns the number of files. A file that fails raises its error and "
        "nothing is staged.");
}

}  // namespace mocapdb::python
