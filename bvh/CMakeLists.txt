# bvh/: BVH text in (lexer, hierarchy, frames) and out. Builds Motion objects;
# knows nothing of the database file.
file(GLOB bvh_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_bvh SOURCES ${bvh_sources} PUBLIC_DEPS mocapdb_motion)
