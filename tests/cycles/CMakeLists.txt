hybridgait_add_gtest(cycles_test OPTIMIZED
  SOURCES stride_map_test.cc cycle_test.cc floquet_test.cc fast_paths_test.cc
          one_pass_test.cc multiple_shooting_test.cc
  LIBS hybridgait::cycles hybridgait::models hybridgait_test_alloc_counter)
