# mocapdb_module(NAME SOURCES... [DEPS ...]) defines a static library for one
# top-level module with the project's warnings. Public headers are included as
# "mocapdb/header.h" (include/), internal ones as "module/header.h" from the
# project root; only include/mocapdb/ is installed (cmake/MocapdbInstall.cmake).
function(mocapdb_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
  if(MOCAPDB_SANITIZE MATCHES "thread" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # Boost.Asio (server/) calls std::atomic_thread_fence, which GCC's ThreadSanitizer
    # cannot model and warns about; the concurrency tests do not run the server.
    target_compile_options(${target} PRIVATE -Wno-error=tsan)
  endif()
  if(MOCAPDB_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # Sanitizer instrumentation changes GCC 12's inlining and makes its flow
    # warnings report false positives inside the standard library (std::regex,
    # std::function); they stay errors in the normal build.
    target_compile_options(${target} PRIVATE -Wno-error=maybe-uninitialized
                                             -Wno-error=uninitialized)
  endif()
endfunction()

function(mocapdb_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  if(NOT ARG_SOURCES)
    message(STATUS "mocapdb: module ${name} has no sources yet; not built")
    return()
  endif()
  add_library(${name} STATIC ${ARG_SOURCES})
  add_library(mocapdb::${name} ALIAS ${name})
  mocapdb_warnings(${name})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_property(GLOBAL APPEND PROPERTY MOCAPDB_MODULES ${name})
endfunction()
