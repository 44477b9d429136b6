# lossy/: the error-bounded lossy encoding of motion (spec/format.md 5.3): the
# value coding, the bit-rate search against the virtual-vertex error, and the
# bytes of a lossy fragment. Knows the motion model and format/, not engine/.
file(GLOB lossy_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_lossy SOURCES ${lossy_sources} PUBLIC_DEPS mocapdb_format mocapdb_motion)
# The decoded bits are part of the format (spec 5.3.2): no contraction into
# fused multiply-adds, whatever -march a build uses.
target_compile_options(mocapdb_lossy PRIVATE -ffp-contract=off)
