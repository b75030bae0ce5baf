hybridgait_add_benchmark(sim_bench SOURCES sim_bench.cc
  LIBS hybridgait::sim hybridgait::models SUNDIALS::cvodes SUNDIALS::nvecserial
       SUNDIALS::sunnonlinsolfixedpoint)
# One stride of each benchmark model with each integrator, against hand-written loops and
# right-hand sides (stride_bench.cc, hand_loops.h, hand_models.h), and the passive biped's cycle
# search against a hand-written Newton loop.
hybridgait_add_benchmark(stride_bench SOURCES stride_bench.cc
  LIBS hybridgait::sim hybridgait::cycles hybridgait::models SUNDIALS::cvodes SUNDIALS::nvecserial
       SUNDIALS::sunnonlinsolfixedpoint)
