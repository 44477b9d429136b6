# Google Benchmark programs. Each *_bench.cc is one executable. They link
# mocapdb_baselines (bench/baselines/): the paper's fragments stored in
# Berkeley DB, Tokyo Cabinet and LMDB behind one interface, mocapdb's own
# store, the memcpy floor and the shared harness. The baseline engines are
# required: a benchmark build without them would compare nothing.
find_package(benchmark REQUIRED)

set(bench_missing_hint "run scripts/install-deps, or configure with -DMOCAPDB_BUILD_BENCH=OFF")
find_path(BERKELEY_DB_INCLUDE_DIR db_cxx.h)
find_library(BERKELEY_DB_CXX_LIBRARY db_cxx)
if(NOT BERKELEY_DB_INCLUDE_DIR OR NOT BERKELEY_DB_CXX_LIBRARY)
  message(FATAL_ERROR "bench: Berkeley DB C++ (db_cxx.h, libdb_cxx; Debian libdb5.3++-dev) "
                      "not found: ${bench_missing_hint}")
endif()
pkg_check_modules(TOKYOCABINET IMPORTED_TARGET tokyocabinet)
if(NOT TOKYOCABINET_FOUND)
  message(FATAL_ERROR "bench: Tokyo Cabinet (pkg-config tokyocabinet; Debian "
                      "libtokyocabinet-dev) not found: ${bench_missing_hint}")
endif()
pkg_check_modules(LMDB IMPORTED_TARGET lmdb)
if(NOT LMDB_FOUND)
  message(FATAL_ERROR "bench: LMDB (pkg-config lmdb; Debian liblmdb-dev) not found: "
                      "${bench_missing_hint}")
endif()

file(GLOB baseline_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/baselines/*.cc)
add_library(mocapdb_baselines STATIC ${baseline_sources})
mocapdb_warnings(mocapdb_baselines)
target_include_directories(mocapdb_baselines PUBLIC ${PROJECT_SOURCE_DIR}
                           PRIVATE ${BERKELEY_DB_INCLUDE_DIR})
target_compile_definitions(mocapdb_baselines PUBLIC MOCAPDB_SHARED_DATA="${MOCAPDB_SHARED_DATA}")
target_link_libraries(mocapdb_baselines
  PUBLIC mocapdb mocapdb_generated_corpus benchmark::benchmark
  PRIVATE ${BERKELEY_DB_CXX_LIBRARY} PkgConfig::TOKYOCABINET PkgConfig::LMDB)

file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
list(FILTER bench_sources EXCLUDE REGEX "pose_search_bench\\.cc$")
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  mocapdb_warnings(${name})
  if(name STREQUAL "import_breakdown_bench")
    # mocapdb against itself (import vs parse): no baseline engine involved.
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
    target_compile_definitions(${name} PRIVATE MOCAPDB_SHARED_DATA="${MOCAPDB_SHARED_DATA}")
    target_link_libraries(${name} PRIVATE mocapdb benchmark::benchmark)
  else()
    target_link_libraries(${name} PRIVATE mocapdb_baselines)
  endif()
endforeach()
# Reading by URL is measured against nginx behind the remote tests' delaying proxy.
target_sources(remote_read_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/remote/http_fixture_support.cc)
target_include_directories(remote_read_bench PRIVATE ${PROJECT_SOURCE_DIR})
# The measurement behind not requiring Boost.Interprocess (README, "The design's libraries").
target_link_libraries(mapping_bench PRIVATE Boost::headers)

# The pose-search benchmark's baselines (Debian libfaiss-dev, libnanoflann-dev):
# benchmarks only, never the library.
find_package(faiss REQUIRED)
find_package(nanoflann REQUIRED)
find_package(OpenMP REQUIRED)
# It needs none of the storage baselines, so it does not link mocapdb_baselines.
add_executable(pose_search_bench ${CMAKE_CURRENT_SOURCE_DIR}/pose_search_bench.cc)
mocapdb_warnings(pose_search_bench)
target_include_directories(pose_search_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(pose_search_bench PRIVATE MOCAPDB_SHARED_DATA="${MOCAPDB_SHARED_DATA}")
target_link_libraries(pose_search_bench PRIVATE mocapdb mocapdb_generated_corpus benchmark::benchmark faiss
                      nanoflann::nanoflann OpenMP::OpenMP_CXX)

# basex_query_bench runs a BaseX server (a JVM) at run time; it builds without
# one and skips its BaseX benchmarks with the reason when none can start.
find_program(BASEX_SERVER basexserver)
if(NOT BASEX_SERVER)
  message(STATUS "bench: basexserver not found: basex_query_bench will skip its BaseX "
                 "benchmarks (scripts/install-deps --bench installs basex and a Java runtime)")
endif()
