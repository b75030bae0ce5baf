# optimize: NLopt over excitation and system parameters of a periodic gait, with periodicity kept
# by an inner Ceres solve or as equality constraints (gradients from the cycles layer).
hybridgait_add_layer(optimize
  SOURCES src/optimize.cc src/stability.cc src/box_bfgs.cc src/transversality.cc
          src/optimal_gaits.cc
  PUBLIC_DEPENDS hybridgait::cycles
  PRIVATE_DEPENDS NLopt::nlopt)
