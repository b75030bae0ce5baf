# Plugins (hybridgait/core/plugin.h, plugin_loader.h): the example plugin of examples/plugin_model
# built in this tree with hybridgait_add_model, the loader's refusals, and the command line with
# --plugin, HYBRIDGAIT_PLUGIN_PATH and a study's plugins. (The same plugin built against an
# installed hybridgait: the ctest plugin_sdk, tests/CMakeLists.txt.)
hybridgait_add_model(plugin_walker ${PROJECT_SOURCE_DIR}/examples/plugin_model/plugin_walker.cc)
hybridgait_set_warnings(plugin_walker)  # the example is held to the project's warnings
# A shared library without an entry point, which the loader must refuse.
add_library(not_a_plugin MODULE not_a_plugin.cc)
set_target_properties(not_a_plugin PROPERTIES PREFIX "")
hybridgait_set_warnings(not_a_plugin)

if(TARGET hybridgait_sim AND TARGET hybridgait_scan)  # the io layer with its study reader
  hybridgait_add_gtest(plugin_test SOURCES plugin_test.cc
                       LIBS hybridgait::models hybridgait::io hybridgait_test_run_command)
  target_compile_definitions(plugin_test PRIVATE
    HYBRIDGAIT_TEST_PLUGIN="$<TARGET_FILE:plugin_walker>"
    HYBRIDGAIT_TEST_NOT_A_PLUGIN="$<TARGET_FILE:not_a_plugin>"
    HYBRIDGAIT_VERSION_EXPECTED="${PROJECT_VERSION}")
  add_dependencies(plugin_test plugin_walker not_a_plugin)
  if(TARGET hybridgait AND TARGET hybridgait_continuation)
    target_compile_definitions(plugin_test PRIVATE HYBRIDGAIT_CLI_PATH="$<TARGET_FILE:hybridgait>")
    add_dependencies(plugin_test hybridgait)
  endif()
endif()
find_package(nlohmann_json 3.10 REQUIRED)
if(TARGET plugin_test)
  target_link_libraries(plugin_test PRIVATE nlohmann_json::nlohmann_json)
endif()
