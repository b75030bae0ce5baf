# scan: grids of simulations over parameters and perturbations (orbit diagrams, basins of
# attraction), run on several threads with results in grid order whatever the schedule.
find_package(Threads REQUIRED)
hybridgait_add_layer(scan
  SOURCES src/parallel.cc src/orbit_diagram.cc src/basin.cc src/sweep.cc
  PUBLIC_DEPENDS hybridgait::cycles
  PRIVATE_DEPENDS Threads::Threads)
