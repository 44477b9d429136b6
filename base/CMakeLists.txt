# base/: what every module shares: Status and Result<T> (include/mocapdb/status.h)
# and number parsing. Knows nothing of motion, files or databases.
mocapdb_module(mocapdb_base SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/status.cc)
