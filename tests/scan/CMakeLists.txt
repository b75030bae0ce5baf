hybridgait_add_gtest(scan_test
  SOURCES scan_test.cc sweep_test.cc
  LIBS hybridgait::scan hybridgait::cycles hybridgait::continuation hybridgait::models)
