# Continuation benchmarks: the simplest walker's branch across slope (points per second, strides per
# point), Newton against Ceres as the corrector, and the rimless wheel.
hybridgait_add_benchmark(continuation_bench
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/continuation_bench.cc
  LIBS hybridgait::continuation hybridgait::models)
