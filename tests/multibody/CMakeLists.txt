hybridgait_add_gtest(multibody_test OPTIMIZED
  SOURCES multibody_test.cc
  LIBS hybridgait::multibody hybridgait_test_alloc_counter)
hybridgait_add_gtest(taylor2_test OPTIMIZED
  SOURCES taylor2_test.cc
  LIBS hybridgait::multibody)
hybridgait_add_gtest(passive_biped_test OPTIMIZED
  SOURCES passive_biped_test.cc
  LIBS hybridgait::models hybridgait_test_alloc_counter)
hybridgait_add_gtest(bounding_quadruped_test OPTIMIZED
  SOURCES bounding_quadruped_test.cc
  LIBS hybridgait::models)
hybridgait_add_gtest(compass_gait_test OPTIMIZED
  SOURCES compass_gait_test.cc
  LIBS hybridgait::models)
hybridgait_add_gtest(walkers_sim_test OPTIMIZED
  SOURCES walkers_sim_test.cc
  LIBS hybridgait::models hybridgait::sim)
# The actuated models through the simulator, stride map and cycles layer.
hybridgait_add_gtest(actuated_models_test OPTIMIZED
  SOURCES quadruped_sim_test.cc actuated_biped_test.cc
  LIBS hybridgait::models hybridgait::cycles hybridgait::sim)
hybridgait_add_gtest(walkers_cycles_test OPTIMIZED
  SOURCES walkers_cycles_test.cc
  LIBS hybridgait::models hybridgait::cycles hybridgait::sim)
hybridgait_add_gtest(multibody_caches_test OPTIMIZED
  SOURCES caches_test.cc generated_test.cc block_solve_test.cc
  LIBS hybridgait::models)
