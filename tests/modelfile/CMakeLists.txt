# Model files: the expression graph, the reader and its errors, the built-in twins.
hybridgait_add_gtest(modelfile_test
  SOURCES expression_test.cc reader_test.cc tree_test.cc
  LIBS hybridgait::modelfile hybridgait_test_alloc_counter)
# The files in models/files/: the built-in twins and the SLIP runner, through the cycles layer.
if(TARGET hybridgait_cycles)
  hybridgait_add_gtest(modelfile_models_test
    SOURCES twin_test.cc slip_test.cc drawing_test.cc conditions_test.cc
    LIBS hybridgait::models hybridgait::cycles hybridgait::sim hybridgait_test_alloc_counter)
  target_compile_definitions(modelfile_models_test PRIVATE
    HYBRIDGAIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Two of them compiled into plugins (hybridgait_add_model(TARGET FILE.toml), generated C++),
  # checked against the files read at run time; modelfile_bench times them.
  if(TARGET hybridgait_emit_cpp)
    foreach(file compass_gait bounding_quadruped)
      hybridgait_add_model(${file}_generated ${PROJECT_SOURCE_DIR}/models/files/${file}.toml)
      string(TOUPPER ${file} upper)
      target_compile_definitions(modelfile_models_test PRIVATE
        HYBRIDGAIT_GENERATED_${upper}="$<TARGET_FILE:${file}_generated>")
      add_dependencies(modelfile_models_test ${file}_generated)
    endforeach()
  endif()
endif()
if(TARGET hybridgait AND TARGET hybridgait_continuation)
  find_package(nlohmann_json 3.10 REQUIRED)
  hybridgait_add_gtest(modelfile_cli_test
    SOURCES cli_test.cc
    LIBS nlohmann_json::nlohmann_json hybridgait_test_run_command)
  target_compile_definitions(modelfile_cli_test PRIVATE
    HYBRIDGAIT_CLI_PATH="$<TARGET_FILE:hybridgait>" HYBRIDGAIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(modelfile_cli_test hybridgait)
endif()
