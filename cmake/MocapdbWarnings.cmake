# mocapdb_module(NAME SOURCES... [DEPS ...]) defines a static library for one
# top-level module with the project's warnings; its headers are included as
# "module/header.h" from the project root.
function(mocapdb_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
  if(MOCAPDB_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # Sanitizer instrumentation changes GCC 12's inlining and makes its flow
    # warnings report false positives inside the standard library (std::regex,
    # std::function); they stay errors in the normal build.
    target_compile_options(${target} PRIVATE -Wno-error=maybe-uninitialized
                                             -Wno-error=uninitialized)
  endif()
endfunction()

function(mocapdb_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS;HEADERS" ${ARGN})
  if(NOT ARG_SOURCES)
    message(STATUS "mocapdb: module ${name} has no sources yet; not built")
    return()
  endif()
  add_library(${name} STATIC ${ARG_SOURCES})
  add_library(mocapdb::${name} ALIAS ${name})
  mocapdb_warnings(${name})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/mocapdb>)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_property(GLOBAL APPEND PROPERTY MOCAPDB_MODULES ${name})
  get_filename_component(dir "${CMAKE_CURRENT_SOURCE_DIR}" NAME)
  if(ARG_HEADERS)
    install(FILES ${ARG_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mocapdb/${dir})
  endif()
endfunction()
