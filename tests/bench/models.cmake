# Cost of the built-in models' hot path (flow map, Jet Jacobian) and of one simulated stride.
hybridgait_add_benchmark(models_bench SOURCES ${CMAKE_CURRENT_LIST_DIR}/models_bench.cc
  LIBS hybridgait::models hybridgait::sim)
