# Pictures: the models' drawings, animation scenes and formats, `hybridgait animate` and the study
# report, checked in headless Chromium and with ffprobe (tools/install-deps installs both).
hybridgait_add_gtest(drawing_test SOURCES drawing_test.cc LIBS hybridgait::pictures
                     hybridgait::models)
hybridgait_add_gtest(plot_test SOURCES plot_test.cc LIBS hybridgait::pictures)
hybridgait_regex_tests(plot_test)
if(HYBRIDGAIT_BUILD_APPS)  # animate and study
  find_package(nlohmann_json 3.10 REQUIRED)
  hybridgait_add_gtest(pictures_cli_test SOURCES pictures_cli_test.cc
                       LIBS nlohmann_json::nlohmann_json hybridgait_test_run_command)
  target_compile_definitions(pictures_cli_test PRIVATE
                             HYBRIDGAIT_CLI_PATH="$<TARGET_FILE:hybridgait>"
                             HYBRIDGAIT_STUDIES_DIR="${PROJECT_SOURCE_DIR}/studies")
  add_dependencies(pictures_cli_test hybridgait)
  hybridgait_regex_tests(pictures_cli_test)
endif()
