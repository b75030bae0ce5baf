include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

get_property(_targets GLOBAL PROPERTY HYBRIDGAIT_EXPORTED_TARGETS)
install(TARGETS ${_targets} EXPORT hybridgaitTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT hybridgaitTargets NAMESPACE hybridgait::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hybridgait)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/hybridgaitConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hybridgaitConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hybridgait)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hybridgaitConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hybridgaitConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/hybridgaitConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/HybridgaitPlugin.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hybridgait)
