hybridgait_add_benchmark(cycles_bench SOURCES cycles_bench.cc
  LIBS hybridgait::cycles hybridgait::models)
