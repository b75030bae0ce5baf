hybridgait_add_gtest(continuation_test
  SOURCES continuation_test.cc branch_output_test.cc
  LIBS hybridgait::continuation hybridgait::io)
hybridgait_add_gtest(continuation_walkers_test
  SOURCES limit_cycle_test.cc
  LIBS hybridgait::continuation hybridgait::models)
