# cli/: the `mocapdb` command. Each subcommand lives in its own cmd_*.cc and registers
# itself (see command.h).
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(mocapdb_cli ${cli_sources})
set_target_properties(mocapdb_cli PROPERTIES OUTPUT_NAME mocapdb)
mocapdb_warnings(mocapdb_cli)
target_link_libraries(mocapdb_cli PRIVATE mocapdb mocapdb_presentation mocapdb_server
  mocapdb_generated_corpus mocapdb_scene_import)
# `mocapdb --version`: the one version, CMake's project VERSION (python/ uses it too).
target_compile_definitions(mocapdb_cli PRIVATE MOCAPDB_VERSION="${PROJECT_VERSION}")
