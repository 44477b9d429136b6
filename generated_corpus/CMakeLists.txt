# generated_corpus/: deterministic generated skeletons, motions and ELAN files, the test
# data of the tests and benchmarks (and of `mocapdb generate` and the demo without
# ../shared). Not part of the installed library.
file(GLOB generated_corpus_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(mocapdb_generated_corpus STATIC ${generated_corpus_sources})
mocapdb_warnings(mocapdb_generated_corpus)
target_include_directories(mocapdb_generated_corpus PUBLIC ${PROJECT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(mocapdb_generated_corpus PUBLIC mocapdb_bvh)
