# Continuation benchmarks: the simplest walker's branch across slope (points per second, strides per
# point), Newton against Ceres as the corrector, and the rimless wheel.
hybridgait_add_benchmark(continuation_bench
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/continuation_bench.cc
  LIBS hybridgait::continuation hybridgait::models)
target_include_directories(continuation_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)  # curve_case.h
# The simplest walker's bifurcation tree P1 -> P8 in one call against the brute-force orbit
# diagram of the same slope range.
hybridgait_add_benchmark(bifurcation_bench
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/bifurcation_bench.cc
  LIBS hybridgait::continuation hybridgait::models hybridgait::scan)
