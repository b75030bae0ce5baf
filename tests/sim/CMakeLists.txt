hybridgait_add_gtest(sim_test OPTIMIZED SOURCES simulator_test.cc
  LIBS hybridgait::sim hybridgait_test_alloc_counter)
