# import/: files into a database. The key rule (spec/keys.md), the collection of
# input files from a command line (directories walked, every bad path reported),
# and the bulk importer (parallel BVH parse, batched commits) that `mocapdb
# import` and C++ users share.
file(GLOB import_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_import SOURCES ${import_sources}
  HEADERS ${CMAKE_CURRENT_SOURCE_DIR}/bulk_importer.h ${CMAKE_CURRENT_SOURCE_DIR}/input_files.h
          ${CMAKE_CURRENT_SOURCE_DIR}/motion_keys.h
  PUBLIC_DEPS mocapdb_engine Threads::Threads)
