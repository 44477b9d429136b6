# interchange/: motion files out (glTF 2.0, npz, CSV; BVH through bvh/), the unit
# rule, the writer chosen by format, and the world poses of a stored motion.
# No Assimp here: reading FBX/glTF/Collada is import's.
find_package(nlohmann_json 3 REQUIRED)
file(GLOB interchange_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_interchange SOURCES ${interchange_sources}
  PUBLIC_DEPS mocapdb_engine mocapdb_bvh mocapdb_motion
  PRIVATE_DEPS nlohmann_json::nlohmann_json Eigen3::Eigen)
