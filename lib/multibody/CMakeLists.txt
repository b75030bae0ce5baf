# Planar multibody dynamics (header templates; the library holds the non-template parts).
hybridgait_add_layer(multibody
  SOURCES src/status.cc
  PUBLIC_DEPENDS hybridgait::core)
