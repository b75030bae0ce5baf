hybridgait_add_gtest(continuation_test
  SOURCES continuation_test.cc branch_output_test.cc
  LIBS hybridgait::continuation hybridgait::io)
