include(CMakePackageConfigHelpers)

get_property(modules GLOBAL PROPERTY MOCAPDB_MODULES)
install(TARGETS mocapdb ${modules} EXPORT mocapdbTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mocapdb)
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
