# import/: files into a database. The key rule (spec/keys.md), the collection of
# input files from a command line (directories walked, every bad path reported),
# and the bulk importer (parallel BVH parse, batched commits) that `mocapdb
# import` and C++ users share. Public headers: mocapdb/motion_keys.h,
# mocapdb/input_files.h, mocapdb/bulk_importer.h.
file(GLOB import_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_import SOURCES ${import_sources}
  PUBLIC_DEPS mocapdb_engine mocapdb_bvh Threads::Threads)
