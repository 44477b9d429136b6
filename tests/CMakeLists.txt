find_package(GTest REQUIRED)
include(GoogleTest)

# One gtest binary per module directory, from every *_test.cc in it.
function(mocapdb_test_dir dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cc
       ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_support.cc)
  if(NOT sources)
    return()
  endif()
  foreach(lib ${ARGN})
    if(NOT TARGET ${lib})
      message(STATUS "mocapdb: tests/${dir} wait for ${lib}; not built")
      return()
    endif()
  endforeach()
  set(target ${dir}_tests)
  add_executable(${target} ${sources})
  mocapdb_warnings(${target})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(${target} PRIVATE ${ARGN} mocapdb_test_support GTest::gtest_main)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "MOCAPDB_BIN=$<TARGET_FILE:mocapdb_cli>")
endfunction()

add_library(mocapdb_test_support STATIC test_support.cc)
mocapdb_warnings(mocapdb_test_support)
target_include_directories(mocapdb_test_support PUBLIC ${PROJECT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(mocapdb_test_support PRIVATE
  MOCAPDB_SHARED_DATA="${MOCAPDB_SHARED_DATA}"
  MOCAPDB_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_link_libraries(mocapdb_test_support PUBLIC mocapdb_base GTest::gtest)

# Under MOCAPDB_UNITY_BUILD these files compile alone: each has an anonymous-namespace
# helper whose name another test file of its binary also defines.
set_source_files_properties(
  motion/kinematics_test.cc synthesis/synthesis_test.cc cli/select_commands_test.cc
  cli/import_keys_test.cc
  scene_import/gltf_reader_test.cc scene_import/collada_reader_test.cc
  scene_import/scene_hostile_test.cc scene_import/inspect_command_test.cc
  reliability/crash_test.cc cli/reader_damage_test.cc cli/first_contact_test.cc
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# The one support library of the database tests, tests/engine and tests/reliability:
# random motions, layouts and bitwise comparisons (database_test_support), source
# motions and phases and the file's region map (reliability_support).
if(TARGET mocapdb_query AND TARGET mocapdb_generated_corpus)
  add_library(mocapdb_database_test_support STATIC support/database_test_support.cc
              support/reliability_support.cc)
  mocapdb_warnings(mocapdb_database_test_support)
  target_link_libraries(mocapdb_database_test_support PUBLIC mocapdb_engine mocapdb_annotation
                        mocapdb_generated_corpus mocapdb_test_support)
endif()

# Motions in memory behind the MotionStore interface, for the selection and synthesis tests.
add_library(mocapdb_memory_store_test_support STATIC support/memory_store_support.cc)
mocapdb_warnings(mocapdb_memory_store_test_support)
target_link_libraries(mocapdb_memory_store_test_support PUBLIC mocapdb_select mocapdb_test_support)

mocapdb_test_dir(base mocapdb_base)
mocapdb_test_dir(motion mocapdb_motion mocapdb_generated_corpus)
mocapdb_test_dir(bvh mocapdb_bvh mocapdb_generated_corpus)
mocapdb_test_dir(format mocapdb_format)
mocapdb_test_dir(engine mocapdb_engine mocapdb_database_test_support)
mocapdb_test_dir(lossy mocapdb_engine mocapdb_database_test_support)
mocapdb_test_dir(import mocapdb_import mocapdb_generated_corpus)
mocapdb_test_dir(scene_import mocapdb_scene_import mocapdb_import mocapdb_generated_corpus)
mocapdb_test_dir(query mocapdb_annotation mocapdb_import mocapdb_generated_corpus)
mocapdb_test_dir(annotation mocapdb_annotation)
mocapdb_test_dir(select mocapdb_select mocapdb_annotation mocapdb_memory_store_test_support
                 mocapdb_generated_corpus)
mocapdb_test_dir(features mocapdb_features mocapdb_generated_corpus)
mocapdb_test_dir(search mocapdb_search mocapdb_annotation mocapdb_generated_corpus)
mocapdb_test_dir(synthesis mocapdb_synthesis mocapdb_memory_store_test_support
                 mocapdb_generated_corpus)
mocapdb_test_dir(evaluation mocapdb_evaluation mocapdb_generated_corpus)
mocapdb_test_dir(generated_corpus mocapdb_generated_corpus)
mocapdb_test_dir(cli mocapdb mocapdb_presentation mocapdb_generated_corpus)
if(TARGET cli_tests)
  # The commands' --json output is read with nlohmann-json (tests/cli/strict_json.h).
  find_package(nlohmann_json 3 REQUIRED)
  target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json)
endif()
mocapdb_test_dir(reliability mocapdb mocapdb_database_test_support)
mocapdb_test_dir(server mocapdb_server mocapdb_generated_corpus)
# Reading by URL from nginx and a fault-injecting proxy on loopback (spec/remote.md).
mocapdb_test_dir(remote mocapdb_engine)
if(TARGET remote_tests)
  target_link_libraries(remote_tests PRIVATE CURL::libcurl)
endif()
mocapdb_test_dir(interchange mocapdb mocapdb_generated_corpus)
mocapdb_test_dir(catalog mocapdb mocapdb_generated_corpus mocapdb_database_test_support)
if(TARGET interchange_tests)
  # The validator script and .tools/ are found from the source tree.
  target_compile_definitions(interchange_tests PRIVATE MOCAPDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
# The baselines of bench/ (built only with MOCAPDB_BUILD_BENCH): the BaseX client and
# PhaseXQuery against a real BaseX server, skipped with the reason when none can start.
mocapdb_test_dir(bench mocapdb_baselines)

# find_package(mocapdb) from an installed tree, and the README's example program.
# Not in sanitizer builds: the installed static libraries would need the
# consumer to link the sanitizer runtimes too; the Release run covers packaging.
if(NOT MOCAPDB_SANITIZE)
  add_test(NAME Install.FindPackageConsumerBuildsAndRunsTheReadmeExample
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(Install.FindPackageConsumerBuildsAndRunsTheReadmeExample PROPERTIES
    TIMEOUT 300)
endif()

# The page in a real browser: headless Chromium driven over the DevTools
# protocol against `mocapdb serve` (tests/web/browser_test.py, standard library
# only). Exit 77 (skipped, with the reason) only when chromium is absent.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME Web.BrowserShowsSkeletonTimelineQueryAndSelection
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/web/browser_test.py
            --mocapdb $<TARGET_FILE:mocapdb_cli> --out ${PROJECT_BINARY_DIR}/web-artifacts)
  set_tests_properties(Web.BrowserShowsSkeletonTimelineQueryAndSelection PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 240)
  # bench/report.py on the committed results writes the committed REPORT.md sections again
  # (standard library only; tomllib needs Python 3.11). About 3 s, no build needed.
  if(Python3_VERSION VERSION_GREATER_EQUAL 3.11)
    add_test(NAME Bench.ReportWritesTheCommittedSectionsAgain
      COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/bench/report_test.py)
    set_tests_properties(Bench.ReportWritesTheCommittedSectionsAgain PROPERTIES TIMEOUT 120)
  endif()
  # An exported .glb played by three.js (Debian's libjs-three GLTFLoader) in the same browser.
  add_test(NAME Interchange.ThreeJsPlaysTheGlbAsMocapdbComputesIt
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/interchange/threejs_test.py
            --mocapdb $<TARGET_FILE:mocapdb_cli> --data ${MOCAPDB_SHARED_DATA})
  set_tests_properties(Interchange.ThreeJsPlaysTheGlbAsMocapdbComputesIt PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 240)
endif()

# The Python module's pytest suite (tests/python), with the build's module first on the path
# and the interpreter it was compiled for. pytest's exit status 5 ("no tests collected") is a
# skip, not a pass and not a failure.
if(TARGET mocapdb_python)
  add_test(NAME Python.pytest
    COMMAND ${MOCAPDB_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MOCAPDB_BIN=$<TARGET_FILE:mocapdb_cli>;MOCAPDB_SHARED_DATA=${MOCAPDB_SHARED_DATA};MOCAPDB_SOURCE_DIR=${PROJECT_SOURCE_DIR};MOCAPDB_BUILD_DIR=${PROJECT_BINARY_DIR};MOCAPDB_PYTHON_INSTALL_DIR=${MOCAPDB_PYTHON_INSTALL_DIR}"
    SKIP_RETURN_CODE 5
    TIMEOUT 300)
endif()
