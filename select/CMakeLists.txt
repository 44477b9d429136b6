# select/: DTW selection over the mapped quaternions (the paper's Algorithm 1)
# and the motion synthesis loop.
file(GLOB select_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
file(GLOB select_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
mocapdb_module(mocapdb_select SOURCES ${select_sources} HEADERS ${select_headers}
  PUBLIC_DEPS mocapdb_engine mocapdb_query
  PRIVATE_DEPS Eigen3::Eigen)
