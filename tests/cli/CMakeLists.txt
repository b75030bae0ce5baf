# lib/io unit tests, and smoke tests of the hybridgait command line that run the real binary.
hybridgait_add_gtest(io_test SOURCES io_test.cc LIBS hybridgait::io)

if(TARGET hybridgait)
  find_package(nlohmann_json 3.10 REQUIRED)
  hybridgait_add_gtest(cli_test SOURCES cli_test.cc LIBS hybridgait::models nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_test PRIVATE HYBRIDGAIT_CLI_PATH="$<TARGET_FILE:hybridgait>")
  add_dependencies(cli_test hybridgait)
endif()
