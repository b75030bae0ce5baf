# cmake -P script of the ctest plugin_sdk: install the built hybridgait into SCRATCH/prefix, build
# the example plugin (examples/plugin_model) from an empty folder against that install as its
# model author's guide says, build the same plugin against headers of another hybridgait version,
# then check both through the installed command line, a study and Python (check.py); generate a
# pendulum's dynamics with hybridgait_generate_dynamics (generated/); and build a plugin from a
# model file (MODEL_FILE, hybridgait_add_model(TARGET FILE.toml)) from an empty folder; run the
# plugins' contract tests (hybridgait_add_model_test): the example's passes, that of a model with
# a wrong hand-written Jacobian (broken/) fails.
include(${CMAKE_CURRENT_LIST_DIR}/../find_package/install.cmake)

# The plugin, from an empty folder: the example's two files, configured and built.
file(MAKE_DIRECTORY ${SCRATCH}/plugin)
file(COPY ${EXAMPLE_DIR}/CMakeLists.txt ${EXAMPLE_DIR}/plugin_walker.cc DESTINATION ${SCRATCH}/plugin)
# The same plugin against another version's headers: the installed version.h with another
# version string, found before the installed one (the plugin could have been built against an
# older install). Built without optimization: it only has to load and be refused.
file(MAKE_DIRECTORY ${SCRATCH}/other_version/include/hybridgait/core)
file(COPY ${EXAMPLE_DIR}/plugin_walker.cc DESTINATION ${SCRATCH}/other_version)
file(READ ${SCRATCH}/prefix/include/hybridgait/core/version.h version_h)
string(REGEX REPLACE "HYBRIDGAIT_VERSION_STRING \"[^\"]*\"" "HYBRIDGAIT_VERSION_STRING \"0.0.0-other\""
       other_version_h "${version_h}")
if(other_version_h STREQUAL version_h)
  message(FATAL_ERROR "the installed version.h has no HYBRIDGAIT_VERSION_STRING")
endif()
file(WRITE ${SCRATCH}/other_version/include/hybridgait/core/version.h "${other_version_h}")
file(WRITE ${SCRATCH}/other_version/CMakeLists.txt [=[
cmake_minimum_required(VERSION 3.20)
project(other_version LANGUAGES CXX)
find_package(hybridgait REQUIRED)
hybridgait_add_model(plugin_walker plugin_walker.cc)
target_include_directories(plugin_walker BEFORE PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
]=])

# A mechanism's generated dynamics in a project of its own (hybridgait_generate_dynamics).
file(COPY ${CMAKE_CURRENT_LIST_DIR}/generated DESTINATION ${SCRATCH})

# A plugin with a wrong hand-written Jacobian and its contract test.
file(COPY ${CMAKE_CURRENT_LIST_DIR}/broken DESTINATION ${SCRATCH})

# A model file as a plugin, from an empty folder: the .toml and three lines of CMake.
file(MAKE_DIRECTORY ${SCRATCH}/from_file)
# The SLIP runner's file too: its diagonal mass matrix's solve is emitted without the off-diagonal
# terms (generated_model.h, the flow program's `flow`).
file(COPY ${MODEL_FILE} ${SLIP_FILE} DESTINATION ${SCRATCH}/from_file)
get_filename_component(model_file_name ${MODEL_FILE} NAME)
get_filename_component(slip_file_name ${SLIP_FILE} NAME)
file(WRITE ${SCRATCH}/from_file/CMakeLists.txt "cmake_minimum_required(VERSION 3.20)
project(from_file LANGUAGES CXX)
find_package(hybridgait REQUIRED)
hybridgait_add_model(compass_gait_generated ${model_file_name})
hybridgait_add_model(slip_generated ${slip_file_name})
")

foreach(project plugin other_version generated from_file broken)
  if(project STREQUAL "plugin")
    set(type Release)
  else()
    set(type "")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SCRATCH}/${project} -B ${SCRATCH}/${project}/build
                          -DCMAKE_PREFIX_PATH=${SCRATCH}/prefix -DCMAKE_BUILD_TYPE=${type}
                  RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "configuring ${project} failed (${rc})")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${SCRATCH}/${project}/build RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "building ${project} failed (${rc})")
  endif()
endforeach()

# The contract tests (hybridgait_add_model_test): the example plugin passes its own, the broken
# one fails (check.py checks the failure's message).
execute_process(COMMAND ${CMAKE_CTEST_COMMAND} --test-dir ${SCRATCH}/plugin/build --output-on-failure
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the example plugin's contract test (hybridgait_add_model_test) failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_CTEST_COMMAND} --test-dir ${SCRATCH}/broken/build
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(rc EQUAL 0 OR NOT out MATCHES "hand_walker_check_hand_walker")
  message(FATAL_ERROR "the contract test of a model with a wrong Jacobian passed (${rc}): ${out}")
endif()

execute_process(COMMAND ${SCRATCH}/generated/build/pendulum_check RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the generated dynamics of the pendulum are wrong (${rc})")
endif()
execute_process(COMMAND ${PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check.py ${SCRATCH}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed plugin failed its checks (${rc})")
endif()
