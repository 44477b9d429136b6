# tools/: the `mocapdb` command. Each subcommand lives in its own cmd_*.cc and
# registers itself (see command.h). tools/synth/ is the generated-data library
# that the synth command, the tests and the benchmarks share.
file(GLOB synth_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/synth/*.cc)
if(NOT synth_sources)
  set(synth_sources ${CMAKE_CURRENT_SOURCE_DIR}/synth/README.md)
endif()
add_library(mocapdb_synth STATIC ${synth_sources})
set_target_properties(mocapdb_synth PROPERTIES LINKER_LANGUAGE CXX)
mocapdb_warnings(mocapdb_synth)
target_include_directories(mocapdb_synth PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(mocapdb_synth PUBLIC mocapdb_bvh)

# What the command and the server share: argument parsing, the JSON writer and
# the JSON shapes (one definition each, see json_shapes.h), the query session.
add_library(mocapdb_cli_common STATIC args.cc json.cc json_shapes.cc key_args.cc
            query_session.cc select_args.cc terminal_text.cc json_reader.cc
            transitions_sidecar.cc)
mocapdb_warnings(mocapdb_cli_common)
target_include_directories(mocapdb_cli_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mocapdb_cli_common PUBLIC mocapdb)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cc)
add_executable(mocapdb_cli main.cc progress.cc ${cli_sources})
set_target_properties(mocapdb_cli PROPERTIES OUTPUT_NAME mocapdb)
mocapdb_warnings(mocapdb_cli)
target_link_libraries(mocapdb_cli PRIVATE mocapdb mocapdb_cli_common mocapdb_server mocapdb_synth
                      mocapdb_scene_import)
