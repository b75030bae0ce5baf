hybridgait_add_layer(cycles
  SOURCES src/cycle.cc src/cycle_options.cc src/floquet.cc src/stride_derivatives.cc src/stride_jacobian.cc
          src/variational_model.cc
  PUBLIC_DEPENDS hybridgait::poincare Ceres::ceres
  PRIVATE_DEPENDS SUNDIALS::cvodes SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
                  SUNDIALS::sunlinsoldense SUNDIALS::sunnonlinsolnewton)
