# results: the numerical layers' results as documents: simulations, cycles with their Floquet
# multipliers, optimizations, continuation branches (also read back: the resume format), sweeps,
# basins and orbit diagrams with their one-line checkpoint records; JSON and CSV.
hybridgait_add_layer(results
  SOURCES src/simulation_json.cc src/cycle_json.cc src/optimize_json.cc src/branch_json.cc
          src/branch_csv.cc src/scan_output.cc src/curve_output.cc
  PUBLIC_DEPENDS hybridgait::text hybridgait::sim hybridgait::cycles hybridgait::continuation
                 hybridgait::optimize hybridgait::scan)
