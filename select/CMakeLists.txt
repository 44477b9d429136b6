# select/: DTW selection over the mapped quaternions (the paper's Algorithm 1): frame
# distances, motion windows, DTW, the Selector, its candidate sources and motion stores.
file(GLOB select_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_select SOURCES ${select_sources}
  PUBLIC_DEPS mocapdb_engine mocapdb_query)
# The DTW kernel vectorises only if sqrt need not set errno and selects may
# evaluate both sides (no floating-point traps are used anywhere).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/dtw.cc PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
