hybridgait_add_gtest(continuation_test
  SOURCES continuation_test.cc branch_output_test.cc branch_switching_test.cc
  LIBS hybridgait::continuation hybridgait::pictures)
hybridgait_add_gtest(continuation_walkers_test
  SOURCES limit_cycle_test.cc one_pass_corrector_test.cc multiple_shooting_continuation_test.cc
  LIBS hybridgait::continuation hybridgait::models)
hybridgait_add_gtest(bifurcation_curve_test
  SOURCES bifurcation_curve_test.cc
  LIBS hybridgait::continuation hybridgait::models hybridgait::modelfile)
target_compile_definitions(bifurcation_curve_test PRIVATE
  HYBRIDGAIT_CUSP_MAP="${CMAKE_CURRENT_SOURCE_DIR}/cusp_map.toml"
  HYBRIDGAIT_FOLD_FLIP_MAP="${CMAKE_CURRENT_SOURCE_DIR}/fold_flip_map.toml"
  HYBRIDGAIT_RESONANCE_1_1_MAP="${CMAKE_CURRENT_SOURCE_DIR}/resonance_1_1_map.toml"
  HYBRIDGAIT_RESONANCE_1_2_MAP="${CMAKE_CURRENT_SOURCE_DIR}/resonance_1_2_map.toml")
target_include_directories(bifurcation_curve_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)  # curve_case.h
hybridgait_add_gtest(bifurcation_walker_test
  SOURCES bifurcation_walker_test.cc
  LIBS hybridgait::continuation hybridgait::models hybridgait::scan)

if(HYBRIDGAIT_BUILD_APPS)
  find_package(nlohmann_json 3.10 REQUIRED)
  hybridgait_add_gtest(continuation_cli_test
    SOURCES cli_continue_test.cc
    LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(continuation_cli_test PRIVATE
    HYBRIDGAIT_CLI_PATH="$<TARGET_FILE:hybridgait>")
  add_dependencies(continuation_cli_test hybridgait)
  hybridgait_add_gtest(curve_cli_test SOURCES cli_curve_test.cc
                       LIBS nlohmann_json::nlohmann_json hybridgait_test_run_command)
  target_compile_definitions(curve_cli_test PRIVATE HYBRIDGAIT_CLI_PATH="$<TARGET_FILE:hybridgait>"
                             HYBRIDGAIT_CUSP_MAP="${CMAKE_CURRENT_SOURCE_DIR}/cusp_map.toml"
                             HYBRIDGAIT_FOLD_FLIP_MAP="${CMAKE_CURRENT_SOURCE_DIR}/fold_flip_map.toml")
  add_dependencies(curve_cli_test hybridgait)
  hybridgait_add_gtest(bifurcations_cli_test
    SOURCES cli_bifurcations_test.cc
    LIBS nlohmann_json::nlohmann_json hybridgait_test_run_command)
  target_compile_definitions(bifurcations_cli_test PRIVATE
    HYBRIDGAIT_CLI_PATH="$<TARGET_FILE:hybridgait>")
  add_dependencies(bifurcations_cli_test hybridgait)
endif()
