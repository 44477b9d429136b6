# Google Benchmark programs. Each *_bench.cc is one executable; the baselines
# (Berkeley DB, Tokyo Cabinet, LMDB) live in bench/baselines/.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  mocapdb_warnings(${name})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE MOCAPDB_SHARED_DATA="${MOCAPDB_SHARED_DATA}")
  target_link_libraries(${name} PRIVATE mocapdb mocapdb_synth benchmark::benchmark)
endforeach()
