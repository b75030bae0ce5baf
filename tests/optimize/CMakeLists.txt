hybridgait_add_gtest(optimize_test OPTIMIZED
  SOURCES optimize_test.cc stride_jacobian_test.cc actuated_biped_optimize_test.cc
  LIBS hybridgait::optimize hybridgait::models)
