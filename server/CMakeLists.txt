# server/: `mocapdb serve`, the read-only HTTP API (spec/http.md) and the page
# of web/, on Boost.Beast. The page's files and three.js (Debian's libjs-three)
# are embedded in the library at build time; nothing is read from disk at run
# time but the database.
set(MOCAPDB_THREE_DIR "/usr/share/javascript/three" CACHE PATH
    "three.js r111 as Debian's libjs-three installs it")
set(three_module "${MOCAPDB_THREE_DIR}/build/three.module.js")
set(orbit_controls "${MOCAPDB_THREE_DIR}/examples/jsm/controls/OrbitControls.js")
foreach(file ${three_module} ${orbit_controls})
  if(NOT EXISTS ${file})
    message(FATAL_ERROR "mocapdb: ${file} is missing: install libjs-three (scripts/install-deps)")
  endif()
endforeach()

file(GLOB web_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/*.html
     ${PROJECT_SOURCE_DIR}/web/*.js ${PROJECT_SOURCE_DIR}/web/*.css ${PROJECT_SOURCE_DIR}/web/*.png)
set(assets "")
foreach(file ${web_files})
  get_filename_component(name ${file} NAME)
  list(APPEND assets "/${name}=${file}")
endforeach()
# OrbitControls imports "../../../build/three.module.js": the URLs keep the
# package's own layout so that relative import resolves.
list(APPEND assets "/vendor/three/build/three.module.js=${three_module}"
     "/vendor/three/examples/jsm/controls/OrbitControls.js=${orbit_controls}")
list(JOIN assets "|" assets_arg)

set(assets_cc ${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cc)
add_custom_command(OUTPUT ${assets_cc}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${assets_cc} "-DASSETS=${assets_arg}"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedAssets.cmake
  DEPENDS ${web_files} ${three_module} ${orbit_controls} ${PROJECT_SOURCE_DIR}/cmake/EmbedAssets.cmake
  COMMENT "Embedding the page's assets"
  VERBATIM)

add_library(mocapdb_server STATIC catalog.cc connection_registry.cc export_routes.cc host_check.cc
            http_server.cc match_grouping.cc match_routes.cc motion_routes.cc own_segment_filter.cc
            query_routes.cc raw_file_route.cc route_workers.cc
            result_routes.cc routes.cc url.cc ${assets_cc})
mocapdb_warnings(mocapdb_server)
target_include_directories(mocapdb_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mocapdb_server PUBLIC mocapdb mocapdb_presentation Boost::headers Threads::Threads)
