hybridgait_add_layer(cycles
  SOURCES src/cycle.cc src/cycle_options.cc src/floquet.cc src/multiple_shooting.cc
  PUBLIC_DEPENDS hybridgait::poincare Ceres::ceres)
