include(CMakePackageConfigHelpers)

get_property(modules GLOBAL PROPERTY MOCAPDB_MODULES)
install(TARGETS mocapdb ${modules} EXPORT mocapdbTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The public API, and only it, by an explicit list (as leveldb installs
# include/leveldb/): internal headers stay beside their code. tests/install
# fails if one of these reaches a header outside this list.
set(MOCAPDB_PUBLIC_HEADERS
  status.h output_file.h
  quaternion.h skeleton.h motion.h
  bvh_reader.h bvh_writer.h scene_reader.h
  layout.h motion_ref.h read_request.h motion_view.h database.h database_snapshot.h sample.h
  annotation.h annotation_import.h phase_index.h phase_query.h
  frame_distance.h motion_window.h dtw.h motion_store.h candidate_source.h selector.h synthesis.h
  motion_keys.h input_files.h bulk_importer.h
  feature_schema.h feature_extractor.h feature_store.h pose_index.h pose_index_store.h pose_cost.h ground_path.h
  path_synthesis.h motion_evaluation.h kinematics.h motion_files.h
  catalog.h shard_writer.h
  mocapdb.h)
list(TRANSFORM MOCAPDB_PUBLIC_HEADERS PREPEND ${PROJECT_SOURCE_DIR}/include/mocapdb/)
file(GLOB present_headers ${PROJECT_SOURCE_DIR}/include/mocapdb/*.h)
foreach(header ${present_headers})
  if(NOT header IN_LIST MOCAPDB_PUBLIC_HEADERS)
    message(FATAL_ERROR "${header} is in include/mocapdb/ but not in MOCAPDB_PUBLIC_HEADERS "
                        "(cmake/MocapdbInstall.cmake): list it, or move it beside its code")
  endif()
endforeach()
install(FILES ${MOCAPDB_PUBLIC_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mocapdb)
install(TARGETS mocapdb_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT mocapdbTargets NAMESPACE mocapdb::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mocapdb)

configure_package_config_file(cmake/mocapdbConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/mocapdbConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mocapdb)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mocapdbConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mocapdbConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/mocapdbConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mocapdb)
