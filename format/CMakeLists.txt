# format/: BVH in and out, the motion model, and the on-disk structures of the
# mapped file format. Knows nothing of engine/, query/ or select/.
file(GLOB format_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
file(GLOB format_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
mocapdb_module(mocapdb_format SOURCES ${format_sources} HEADERS ${format_headers})
