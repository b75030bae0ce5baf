hybridgait_add_layer(core
  SOURCES src/layout.cc src/errors.cc src/model.cc src/registry.cc src/log.cc src/excitation.cc
          src/option_schema.cc src/interrupt.cc src/plugin_loader.cc
  PUBLIC_DEPENDS Eigen3::Eigen Ceres::ceres spdlog::spdlog
  PRIVATE_DEPENDS ${CMAKE_DL_LIBS})
# hybridgait/core/version.h: the project's version, which plugins record (core/plugin.h).
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/hybridgait/core/version.h @ONLY)
target_include_directories(hybridgait_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/hybridgait/core/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hybridgait/core)
