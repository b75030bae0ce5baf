hybridgait_add_gtest(optimize_test
  SOURCES optimize_test.cc stride_jacobian_test.cc
  LIBS hybridgait::optimize hybridgait::models)
