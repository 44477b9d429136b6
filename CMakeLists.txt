cmake_minimum_required(VERSION 3.25)
project(mocapdb VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MOCAPDB_BUILD_TESTS "Build the test suite" ON)
option(MOCAPDB_BUILD_BENCH "Build the benchmarks" ON)
option(MOCAPDB_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
set(MOCAPDB_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined or thread")
# CI builds every configuration from clean; compiling each target as a few unity
# sources parses the standard, gtest and Xerces headers once per batch instead of
# once per file. Off by default: a normal build keeps one object per source file.
option(MOCAPDB_UNITY_BUILD "Compile targets as unity (jumbo) sources, as CI does" OFF)
if(MOCAPDB_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

include(GNUInstallDirs)
include(cmake/MocapdbWarnings.cmake)

find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(XercesC REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
# Reading a database by URL (engine/http_range_client.cc, spec/remote.md).
find_package(CURL REQUIRED)
# FBX, glTF and Collada in (scene_import/ only): Debian's assimp CMake package names targets it
# does not define (draco::draco), so it is found through its pkg-config file.
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)

if(MOCAPDB_SANITIZE)
  add_compile_options(-fsanitize=${MOCAPDB_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${MOCAPDB_SANITIZE})
endif()
if(MOCAPDB_BUILD_FUZZ)
  # Coverage instrumentation for every library; the fuzz targets add the libFuzzer main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Where tests and benchmarks look for ../shared/data; the environment variable
# MOCAPDB_DATA overrides it at run time.
set(MOCAPDB_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Shared test data")

add_subdirectory(base)
add_subdirectory(motion)
add_subdirectory(bvh)
add_subdirectory(format)
add_subdirectory(lossy)
add_subdirectory(engine)
add_subdirectory(import)
add_subdirectory(scene_import)
add_subdirectory(query)
add_subdirectory(annotation)
add_subdirectory(select)
add_subdirectory(features)
add_subdirectory(search)
add_subdirectory(synthesis)
add_subdirectory(evaluation)
add_subdirectory(interchange)
add_subdirectory(catalog)

add_library(mocapdb INTERFACE)
add_library(mocapdb::mocapdb ALIAS mocapdb)
foreach(module mocapdb_base mocapdb_motion mocapdb_bvh mocapdb_format mocapdb_lossy mocapdb_engine mocapdb_import mocapdb_query
               mocapdb_annotation mocapdb_select mocapdb_features mocapdb_search mocapdb_synthesis
               mocapdb_evaluation mocapdb_interchange mocapdb_catalog)
  if(TARGET ${module})
    target_link_libraries(mocapdb INTERFACE ${module})
  endif()
endforeach()

add_subdirectory(generated_corpus)
add_subdirectory(presentation)
add_subdirectory(server)
add_subdirectory(cli)
# Every subcommand file has its own anonymous-namespace kUsage: one object each.
set_target_properties(mocapdb_cli PROPERTIES UNITY_BUILD OFF)
add_subdirectory(python)

# bench/ before tests/: tests/bench tests the baselines the benchmarks compare.
if(MOCAPDB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MOCAPDB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MOCAPDB_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(cmake/MocapdbInstall.cmake)
