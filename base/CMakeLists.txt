# base/: what every module shares: Status and Result<T> (include/mocapdb/status.h),
# number parsing, the CPU features the SIMD kernels dispatch on (cpu_features.h), and the
# checked reading and writing of whole files (input_file.h,
# include/mocapdb/output_file.h, with fault injection for tests). Knows nothing of
# motion or databases.
mocapdb_module(mocapdb_base SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/status.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/fault_injection.cc ${CMAKE_CURRENT_SOURCE_DIR}/input_file.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/output_file.cc)
