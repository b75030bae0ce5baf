hybridgait_add_benchmark(sim_bench SOURCES sim_bench.cc
  LIBS hybridgait::sim hybridgait::models SUNDIALS::cvodes SUNDIALS::nvecserial
       SUNDIALS::sunnonlinsolfixedpoint)
