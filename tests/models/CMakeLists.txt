# Model tests: the contract every registered model passes, and each model's closed-form checks
# (no simulator needed).
hybridgait_add_gtest(models_test
  SOURCES model_contract_test.cc simplest_walker_test.cc rimless_wheel_test.cc
          bouncing_ball_test.cc
  LIBS hybridgait::models hybridgait::poincare hybridgait_test_alloc_counter)
target_compile_definitions(models_test PRIVATE HYBRIDGAIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Reference tests through the simulator: published numbers, closed forms and invariants.
hybridgait_add_gtest(models_sim_test SOURCES models_sim_test.cc
  LIBS hybridgait::models hybridgait::sim)
