# Pseudo-arclength continuation (generic, on ContinuationProblem) with stability and bifurcation
# detection, branch output (CSV, JSON, SVG), and the limit-cycle adapter on top of
# hybridgait::cycles when that layer is present.
find_package(nlohmann_json 3.9 REQUIRED)
set(_sources src/problem.cc src/continuation.cc src/branch_output.cc)
hybridgait_add_layer(continuation
  SOURCES ${_sources}
  PUBLIC_DEPENDS hybridgait::core Eigen3::Eigen Ceres::ceres
  # Header-only and used only in branch_output.cc: not part of the installed interface.
  PRIVATE_DEPENDS $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
