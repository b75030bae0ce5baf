hybridgait_add_layer(poincare
  SOURCES src/stride_map.cc
  PUBLIC_DEPENDS hybridgait::sim)
