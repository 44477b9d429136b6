# evaluation/: how good a synthesized motion is (spec/evaluation.md): foot sliding and
# the pose and velocity jumps at its transitions.
file(GLOB evaluation_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_evaluation SOURCES ${evaluation_sources}
  PUBLIC_DEPS mocapdb_synthesis mocapdb_features)
