# scene_import/: FBX, glTF and Collada files in (spec/scene-import.md), through Assimp. The only
# module that links Assimp: nothing on the read path, and not import/, depends on it (the
# command hands this reader to the bulk importer). Public header: mocapdb/scene_reader.h.
file(GLOB scene_import_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_scene_import SOURCES ${scene_import_sources}
  PUBLIC_DEPS mocapdb_motion mocapdb_interchange PRIVATE_DEPS mocapdb_base PkgConfig::ASSIMP Eigen3::Eigen)
