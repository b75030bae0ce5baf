hybridgait_add_layer(core
  SOURCES src/layout.cc src/errors.cc src/model.cc src/registry.cc src/log.cc src/excitation.cc
          src/option_schema.cc src/interrupt.cc
  PUBLIC_DEPENDS Eigen3::Eigen Ceres::ceres spdlog::spdlog)
