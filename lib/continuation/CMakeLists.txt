# Pseudo-arclength continuation (generic, on ContinuationProblem) with stability and bifurcation
# detection, branch switching at period doublings and branch points with normal forms, the
# bifurcation tree, two-parameter bifurcation curves, and the limit-cycle adapter over the stride
# map and the cycles layer. Branch documents (CSV, JSON) are in hybridgait::results
# (results/branch_output.h), the branch plot in hybridgait::pictures.
set(_sources src/problem.cc src/continuation_options.cc src/continuation_engine.cc src/corrector.cc
             src/tracer.cc src/bifurcation_location.cc src/continuation.cc src/limit_cycle_problem.cc
             src/branch_switching.cc src/bifurcation_tree.cc src/bifurcation_curve.cc
             src/branch_guard.cc src/shooting_segments.cc)
hybridgait_add_layer(continuation
  SOURCES ${_sources}
  PUBLIC_DEPENDS hybridgait::core hybridgait::cycles Eigen3::Eigen Ceres::ceres)
