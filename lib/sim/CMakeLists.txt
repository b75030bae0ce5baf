hybridgait_add_layer(sim
  SOURCES src/simulator.cc src/cvode_integrator.cc src/dopri5_integrator.cc src/event_log.cc src/options.cc
  PUBLIC_DEPENDS hybridgait::core
  PRIVATE_DEPENDS SUNDIALS::cvodes SUNDIALS::nvecserial SUNDIALS::sunnonlinsolfixedpoint
                  SUNDIALS::sunnonlinsolnewton SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense)
