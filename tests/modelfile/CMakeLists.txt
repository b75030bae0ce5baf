# Model files: the expression graph, the reader and its errors, the built-in twins.
hybridgait_add_gtest(modelfile_test
  SOURCES expression_test.cc reader_test.cc
  LIBS hybridgait::modelfile hybridgait_test_alloc_counter)
if(TARGET hybridgait_cycles)
  hybridgait_add_gtest(modelfile_twin_test
    SOURCES twin_test.cc
    LIBS hybridgait::models hybridgait::cycles hybridgait::sim)
  target_compile_definitions(modelfile_twin_test PRIVATE
    HYBRIDGAIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(TARGET hybridgait_cycles)
  hybridgait_add_gtest(modelfile_slip_test
    SOURCES slip_test.cc
    LIBS hybridgait::models hybridgait::cycles hybridgait::sim)
  target_compile_definitions(modelfile_slip_test PRIVATE
    HYBRIDGAIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
