# Model files: the expression graph, the reader and its errors, the built-in twins.
hybridgait_add_gtest(modelfile_test
  SOURCES expression_test.cc reader_test.cc tree_test.cc
  LIBS hybridgait::modelfile hybridgait_test_alloc_counter)
# Two of the files compiled into plugins (hybridgait_add_model(TARGET FILE.toml), generated C++):
# hybridgait_use_generated_models(<target>) builds them first and gives <target> their paths as
# HYBRIDGAIT_GENERATED_COMPASS_GAIT and HYBRIDGAIT_GENERATED_BOUNDING_QUADRUPED (twin_test.cc
# checks them against the files read at run time, modelfile_bench times them).
set(HYBRIDGAIT_GENERATED_MODELS compass_gait bounding_quadruped CACHE INTERNAL "model files built into plugins")
if(TARGET hybridgait_emit_cpp)
  foreach(file IN LISTS HYBRIDGAIT_GENERATED_MODELS)
    hybridgait_add_model(${file}_generated ${PROJECT_SOURCE_DIR}/models/files/${file}.toml)
    hybridgait_set_warnings(${file}_generated)  # the generated code is held to the project's warnings
  endforeach()
endif()
function(hybridgait_use_generated_models target)
  if(NOT TARGET hybridgait_emit_cpp)
    return()
  endif()
  foreach(file IN LISTS HYBRIDGAIT_GENERATED_MODELS)
    string(TOUPPER ${file} upper)
    target_compile_definitions(${target} PRIVATE
      HYBRIDGAIT_GENERATED_${upper}="$<TARGET_FILE:${file}_generated>")
    add_dependencies(${target} ${file}_generated)
  endforeach()
endfunction()

# The files in models/files/: the built-in twins and the SLIP runner, through the cycles layer.
if(TARGET hybridgait_continuation)
  hybridgait_add_gtest(modelfile_models_test
    SOURCES twin_test.cc slip_test.cc drawing_test.cc conditions_test.cc
    LIBS hybridgait::models hybridgait::continuation hybridgait::cycles hybridgait::sim
         hybridgait_test_alloc_counter)
  target_compile_definitions(modelfile_models_test PRIVATE
    HYBRIDGAIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  hybridgait_use_generated_models(modelfile_models_test)
endif()
if(TARGET hybridgait AND TARGET hybridgait_continuation)
  find_package(nlohmann_json 3.10 REQUIRED)
  hybridgait_add_gtest(modelfile_cli_test
    SOURCES cli_test.cc
    LIBS nlohmann_json::nlohmann_json hybridgait_test_run_command)
  target_compile_definitions(modelfile_cli_test PRIVATE
    HYBRIDGAIT_CLI_PATH="$<TARGET_FILE:hybridgait>" HYBRIDGAIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(modelfile_cli_test hybridgait)
  if(TARGET hybridgait_emit_cpp)
    target_compile_definitions(modelfile_cli_test PRIVATE
      HYBRIDGAIT_EMIT_CPP_PATH="$<TARGET_FILE:hybridgait_emit_cpp>")
    add_dependencies(modelfile_cli_test hybridgait_emit_cpp)
  endif()
endif()
