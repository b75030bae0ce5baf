hybridgait_add_gtest(multibody_test
  SOURCES multibody_test.cc
  LIBS hybridgait::multibody hybridgait_test_alloc_counter)
hybridgait_add_gtest(passive_biped_test
  SOURCES passive_biped_test.cc
  LIBS hybridgait::models hybridgait_test_alloc_counter)
hybridgait_add_gtest(compass_gait_test
  SOURCES compass_gait_test.cc
  LIBS hybridgait::models)
