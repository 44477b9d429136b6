# engine/: the database (open, put, get, views, relayout, compact); the public API.
file(GLOB engine_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_engine SOURCES ${engine_sources}
  PUBLIC_DEPS mocapdb_format mocapdb_lossy Threads::Threads
  PRIVATE_DEPS PkgConfig::ZSTD CURL::libcurl)
