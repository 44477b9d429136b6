// The `mocapdb` Python module: a thin pybind11 layer over the public C++ API
// (include/mocapdb). No logic of its own: every call is one or a few C++ calls,
// Status becomes an exception (errors.cc), arrays borrow from the map.
#include "python/binding.h"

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
  m.attr("__version__") = MOCAPDB_VERSION;  // CMake's project VERSION, as `mocapdb --version`
}
