# query/: ELAN and ANVIL import (the only module that links Xerces-C++), the
# compiled phase index, and PhaseQuery.
file(GLOB query_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_query SOURCES ${query_sources}
  PUBLIC_DEPS mocapdb_engine
  PRIVATE_DEPS XercesC::XercesC)
