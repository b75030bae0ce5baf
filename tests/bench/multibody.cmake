hybridgait_add_benchmark(multibody_bench SOURCES multibody_bench.cc
  LIBS hybridgait::models hybridgait::sim)
