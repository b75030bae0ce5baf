# poincare: the stride map (one or N strides from the section back to it, free / periodic /
# dependent coordinates by name) and its derivatives: forward sensitivities with the saltation
# matrices at the events (stride_derivatives.h), the Jacobian of the map in its unknowns and
# parameters (stride_jacobian.h), the variational model they integrate, and the model contract's
# checks (model_check.h: hybridgait check-model, tests/models).
hybridgait_add_layer(poincare
  SOURCES src/stride_map.cc src/stride_derivatives.cc src/stride_jacobian.cc src/variational_model.cc
          src/model_check.cc
  PUBLIC_DEPENDS hybridgait::sim
  PRIVATE_DEPENDS SUNDIALS::cvodes SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
                  SUNDIALS::sunlinsoldense SUNDIALS::sunnonlinsolnewton)
