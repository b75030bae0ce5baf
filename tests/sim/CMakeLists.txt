hybridgait_add_gtest(sim_test SOURCES simulator_test.cc
  LIBS hybridgait::sim hybridgait_test_alloc_counter)
