// The `mocapdb` Python module: a thin pybind11 layer over the public C++ API
// (include/mocapdb). No logic of its own: every call is one or a few C++ calls,
// Status becomes an exception (errors.cc), arrays borrow from the map.
#include <dlfcn.h>

#include <filesystem>
#include <string>

#include "python/binding.h"

namespace {

// The folder of the module's pure-Python submodules (mocapdb.torch): mocapdb/ beside this shared
// object, in the build tree as where it is installed. The importer sets __file__ only after
// PYBIND11_MODULE returns, so the dynamic loader says where the object is.
pybind11::list SubmoduleSearchPath() {
  static const char kAnchor = 0;
  pybind11::list path;
  Dl_info info{};
  if (dladdr(&kAnchor, &info) != 0 && info.dli_fname != nullptr) {
    path.append((std::filesystem::path(info.dli_fname).parent_path() / "mocapdb").string());
  }
  return path;
}

}  // namespace

PYBIND11_MODULE(mocapdb, m) {
  namespace python = mocapdb::python;
  // numpy's C API table is a function-local static of pybind11, filled on first use by
  // importing numpy. Filled from two threads at once, the second waits on the static's guard
  // holding the GIL that the first needs to finish the import: fill it here, under the GIL.
  pybind11::detail::npy_api::get();
  m.doc() =
      "mocapdb: a memory-mapped motion-capture database. Motions as numpy arrays read straight "
      "from the map, PhaseQuery over ELAN/ANVIL annotations, DTW selection.";
  python::RegisterErrors(m);
  python::BindSkeleton(m);
  python::BindBvh(m);
  python::BindMotion(m);
  python::BindDatabase(m);
  python::BindQuery(m);
  python::BindSelect(m);
  python::BindSample(m);
  python::BindMatch(m);
  python::BindImport(m);
  python::BindPhases(m);
  python::BindSlice(m);
  // A __path__ makes the extension module a package too: `import mocapdb.torch` finds the
  // submodule in SubmoduleSearchPath() without importing torch for every `import mocapdb`.
  m.attr("__path__") = SubmoduleSearchPath();
  m.attr("__version__") = MOCAPDB_VERSION;  // CMake's project VERSION, as `mocapdb --version`
}
