# libFuzzer targets, built with clang (-DMOCAPDB_BUILD_FUZZ=ON, CXX=clang++-14).
# Each *_fuzz.cc is one target; its seed corpus is made by scripts/fuzz from
# tests/data, ../shared/data and generated files. CI runs each for a short fixed
# time (scripts/fuzz --seconds N); run longer by hand.
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cc)
foreach(source ${fuzz_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  mocapdb_warnings(${name})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  # The read path only: nothing here needs select/ (keeps the fuzz build short); the scene
  # reader (and so Assimp) only for its own target.
  target_link_libraries(${name} PRIVATE mocapdb_bvh mocapdb_format mocapdb_lossy mocapdb_engine mocapdb_annotation)
  if(name STREQUAL "scene_reader_fuzz")
    target_link_libraries(${name} PRIVATE mocapdb_scene_import)
  endif()
endforeach()
