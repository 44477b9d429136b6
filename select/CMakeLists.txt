# select/: DTW selection over the mapped quaternions (the paper's Algorithm 1)
# and the motion synthesis loop.
file(GLOB select_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_select SOURCES ${select_sources}
  PUBLIC_DEPS mocapdb_engine mocapdb_query
  PRIVATE_DEPS Eigen3::Eigen)
# The DTW kernel vectorises only if sqrt need not set errno and selects may
# evaluate both sides (no floating-point traps are used anywhere).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/dtw.cc PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
# The pose scan's and block tree's AVX2 clones and the brute force must round alike: no FMA contraction
# (-Wno-psabi: its 8-lane vectors are passed only between inlined internal helpers).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/pose_scan.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/pose_block_tree.cc PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;-Wno-psabi")
