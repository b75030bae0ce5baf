# Pseudo-arclength continuation (generic, on ContinuationProblem) with stability and bifurcation
# detection; the limit-cycle adapter on top of hybridgait::cycles when that layer is present.
set(_sources src/problem.cc src/continuation.cc)
hybridgait_add_layer(continuation
  SOURCES ${_sources}
  PUBLIC_DEPENDS hybridgait::core Eigen3::Eigen Ceres::ceres)
