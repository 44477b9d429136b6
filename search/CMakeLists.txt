# search/: exact pose search over the stored features (PoseIndex): the block tree, the
# scan kernels, the candidates of a PhaseQuery's hits, and the DTW rerank.
file(GLOB search_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_search SOURCES ${search_sources}
  PUBLIC_DEPS mocapdb_features mocapdb_select mocapdb_query)
# The pose scan's and block tree's AVX2 clones and the brute force must round alike: no FMA contraction
# (-Wno-psabi: its 8-lane vectors are passed only between inlined internal helpers).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/pose_scan.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/pose_block_tree.cc PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;-Wno-psabi")
