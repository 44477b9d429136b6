# catalog/: many database files read as one library (spec/catalog.md): the catalog file,
# routing by key, the merged phase and pose indexes, and splitting a database into shards.
file(GLOB catalog_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_catalog SOURCES ${catalog_sources}
  PUBLIC_DEPS mocapdb_engine mocapdb_query mocapdb_select mocapdb_features mocapdb_search)
