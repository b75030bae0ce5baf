hybridgait_add_gtest(optimize_test OPTIMIZED
  SOURCES optimize_test.cc stride_jacobian_test.cc actuated_biped_optimize_test.cc
    stability_test.cc box_bfgs_test.cc transversality_test.cc
    multiple_shooting_optimize_test.cc
  LIBS hybridgait::optimize hybridgait::models)
# GCC 12 with the sanitizers' flags reports a possibly uninitialized vector inside a disengaged
# std::optional<std::vector<std::string>> (StrideMapOptions::free_states) when the options are
# copied: a false positive, like the <regex> one of hybridgait_regex_tests.
if(HYBRIDGAIT_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(optimize_test PRIVATE -Wno-maybe-uninitialized)
endif()
