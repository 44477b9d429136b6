# presentation/: what the command and the server share: argument and option parsing, the
# JSON writer and reader, the JSON shapes (one definition each, see json_shapes.h), the
# query session, terminal text and the synthesis sidecar. nlohmann-json (Debian
# nlohmann-json3-dev) reads the sidecar through its SAX interface (sidecar_reader.cc) and
# CLI11 (Debian libcli11-dev, header only) parses the arguments (args.cc); both stay
# private to this library, included by one source file each.
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
file(GLOB presentation_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(mocapdb_presentation STATIC ${presentation_sources})
mocapdb_warnings(mocapdb_presentation)
target_include_directories(mocapdb_presentation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mocapdb_presentation PUBLIC mocapdb PRIVATE nlohmann_json::nlohmann_json
  CLI11::CLI11)
