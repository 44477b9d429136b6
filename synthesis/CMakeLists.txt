# synthesis/: new motion from stored motion: the paper's Figure 1 loop (queries and
# selection) and motion matching along a ground path, with inertialized switches.
file(GLOB synthesis_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_synthesis SOURCES ${synthesis_sources}
  PUBLIC_DEPS mocapdb_search mocapdb_select)
