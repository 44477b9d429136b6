# query/: the compiled phase index (reading and building its section) and PhaseQuery
# (parse, plan, evaluate eagerly or lazily). The annotation files it is built from are
# read by annotation/.
file(GLOB query_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_query SOURCES ${query_sources}
  PUBLIC_DEPS mocapdb_engine)
