# format/: the mapped file format and nothing else: the on-disk structs
# (file_format*.h, phase_index_format.h), the checksum and the skeleton codec.
# Knows nothing of engine/, query/ or select/.
file(GLOB format_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_format SOURCES ${format_sources} PUBLIC_DEPS mocapdb_motion)
