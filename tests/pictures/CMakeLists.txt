# Pictures: the models' drawings, animation scenes and formats, `hybridgait animate` and the study
# report, checked in headless Chromium and with ffprobe (tools/install-deps installs both).
hybridgait_add_gtest(drawing_test SOURCES drawing_test.cc LIBS hybridgait::io hybridgait::models
                     hybridgait::cycles)
if(TARGET hybridgait AND TARGET hybridgait_continuation)  # animate and study are built
  find_package(nlohmann_json 3.10 REQUIRED)
  hybridgait_add_gtest(pictures_cli_test SOURCES pictures_cli_test.cc
                       LIBS nlohmann_json::nlohmann_json hybridgait_test_run_command)
  target_compile_definitions(pictures_cli_test PRIVATE
                             HYBRIDGAIT_CLI_PATH="$<TARGET_FILE:hybridgait>"
                             HYBRIDGAIT_STUDIES_DIR="${PROJECT_SOURCE_DIR}/studies")
  add_dependencies(pictures_cli_test hybridgait)
endif()
if(TARGET hybridgait_continuation)  # the branch plot
  hybridgait_add_gtest(plot_test SOURCES plot_test.cc LIBS hybridgait::io)
endif()
hybridgait_regex_tests(plot_test pictures_cli_test)
