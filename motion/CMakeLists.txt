# motion/: the in-memory motion model (Quat, Skeleton, Motion; public headers in
# include/mocapdb/), Euler-angle conversion and forward kinematics.
file(GLOB motion_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_motion SOURCES ${motion_sources} PUBLIC_DEPS mocapdb_base
  PRIVATE_DEPS Eigen3::Eigen)
