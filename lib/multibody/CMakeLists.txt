# Planar multibody dynamics (header templates; the library holds the non-template parts).
hybridgait_add_layer(multibody
  SOURCES src/status.cc
  PUBLIC_DEPENDS hybridgait::core)
# The dynamics generator's headers (codegen/include: the tracer and its driver), installed for
# plugins' generators (hybridgait_generate_dynamics, cmake/HybridgaitPlugin.cmake).
install(DIRECTORY codegen/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
