hybridgait_add_layer(sim
  SOURCES src/simulator.cc src/cvode_integrator.cc src/dopri5_integrator.cc
          src/dopri5_small.cc src/event_log.cc src/options.cc
  PUBLIC_DEPENDS hybridgait::core
  PRIVATE_DEPENDS SUNDIALS::cvodes SUNDIALS::nvecserial SUNDIALS::sunnonlinsolfixedpoint
                  SUNDIALS::sunnonlinsolnewton SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense)
# The small Dormand-Prince integrators without auto-vectorisation: a vectorised stage sum reads a
# right-hand side's freshly stored derivatives two at a time, which the processor cannot forward
# from the pending stores (src/dopri5_integrator.h).
set_source_files_properties(src/dopri5_small.cc PROPERTIES COMPILE_OPTIONS
  "$<$<CXX_COMPILER_ID:GNU>:-fno-tree-vectorize;-fno-tree-slp-vectorize>;$<$<CXX_COMPILER_ID:Clang>:-fno-vectorize;-fno-slp-vectorize>")
