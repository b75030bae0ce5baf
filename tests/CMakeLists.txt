find_package(GTest REQUIRED)
include(GoogleTest)

# hybridgait_add_gtest(<name> [OPTIMIZED] SOURCES ... LIBS ...): one GoogleTest program, its tests
# registered with ctest one by one.
#
# Test programs check results, not speed, so their own code compiles at low optimisation (the
# libraries they test keep theirs): -O1 in Release (after the build type's -O3, so it wins), -O0
# in sanitizer builds (ASan and UBSan work at any level). Measured on tests/cli/study_test.cc:
# 24 -> 16 s CPU in Release, 49 -> 22 s under the sanitizers (CPU seconds per translation unit).
# OPTIMIZED keeps -O1 under the sanitizers, for programs that instantiate a model's dynamics in
# their own code (an -O0 copy of a template the library also uses may be the one the linker keeps).
function(hybridgait_add_gtest name)
  cmake_parse_arguments(ARG "OPTIMIZED" "" "SOURCES;LIBS" ${ARGN})
  hybridgait_add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  hybridgait_unity_build(${name})
  if(HYBRIDGAIT_SANITIZE)
    if(NOT ARG_OPTIMIZED)
      hybridgait_sanitize_at_o0(${name})
    endif()
  else()
    target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

# hybridgait_regex_tests(<target>...): GCC 12's libstdc++ <regex> trips a false
# -Wmaybe-uninitialized with the sanitizers' flags (inside std::function in regex_automaton.h);
# the tests' own code is unaffected, so the warning is off for targets that use <regex>.
function(hybridgait_regex_tests)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    foreach(t IN LISTS ARGN)
      target_compile_options(${t} PRIVATE -Wno-maybe-uninitialized)
    endforeach()
  endif()
endfunction()

# Allocation counting for tests that prove a hot path allocates nothing.
add_library(hybridgait_test_alloc_counter STATIC support/alloc_counter.cc)
target_include_directories(hybridgait_test_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_features(hybridgait_test_alloc_counter PUBLIC cxx_std_17)
hybridgait_set_warnings(hybridgait_test_alloc_counter)
# Running the hybridgait binary from CLI tests.
add_library(hybridgait_test_run_command STATIC support/run_command.cc)
target_include_directories(hybridgait_test_run_command PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_features(hybridgait_test_run_command PUBLIC cxx_std_17)
hybridgait_set_warnings(hybridgait_test_run_command)

foreach(area core sim models multibody modelfile cycles continuation optimize scan cli pictures plugins bench)
  add_subdirectory(${area})
endforeach()

# The layer rule (docs/architecture.md): includes and links of lib/ only downwards, and no layer
# above 15% of lib/'s lines (tests/layers/check_layers.cmake prints each layer's share).
add_test(NAME layers
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} "-DLAYERS=${HYBRIDGAIT_LAYERS}"
          -DMAX_SHARE=15 -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.cmake)
# docs/layers.svg, the architecture page's picture of the layers, drawn from the same list and the
# layers' links: fails when a layer or a link changes and the picture was not redrawn.
if(Python3_EXECUTABLE)
  add_test(NAME layers_picture COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/layers_svg --check)
endif()

# Install into a scratch prefix and build a downstream project against it with find_package().
# (Not in sanitizer builds: the consumer would need the sanitizer runtime flags too.)
if(NOT HYBRIDGAIT_SANITIZE)
add_test(NAME find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DHYBRIDGAIT_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/find_package
    -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/find_package_scratch
    -P ${CMAKE_CURRENT_SOURCE_DIR}/find_package/run.cmake)
set_tests_properties(find_package_consumer PROPERTIES TIMEOUT 600)
# The SDK: the example plugin (examples/plugin_model) built from an empty folder against a scratch
# install, run through the installed command line, a study and Python; a plugin built against
# another version refused, a plugin generated from a model file (tests/plugin_sdk).
if(TARGET hybridgait)
  add_test(NAME plugin_sdk
    COMMAND ${CMAKE_COMMAND}
      -DHYBRIDGAIT_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/examples/plugin_model
      -DMODEL_FILE=${PROJECT_SOURCE_DIR}/models/files/compass_gait.toml
      -DSLIP_FILE=${PROJECT_SOURCE_DIR}/models/files/slip_runner.toml
      -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/plugin_sdk_scratch
      -DPYTHON=/usr/bin/python3
      -P ${CMAKE_CURRENT_SOURCE_DIR}/plugin_sdk/run.cmake)
  set_tests_properties(plugin_sdk PROPERTIES TIMEOUT 600)
endif()
endif()

# The Python module's pytest tests (python/, HYBRIDGAIT_PYTHON).
if(HYBRIDGAIT_PYTHON)
  add_subdirectory(python)
endif()
