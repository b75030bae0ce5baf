# Google Benchmark programs (not run by ctest; see BENCHMARKS.md for the commands and figures).
# Each area keeps its benchmarks in <area>.cmake beside this file. floor.cmake also holds the
# test of the quadruped floor against the simulator.
include(${CMAKE_CURRENT_SOURCE_DIR}/floor.cmake)
if(NOT HYBRIDGAIT_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)

function(hybridgait_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  hybridgait_add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
endfunction()

foreach(area sim models multibody modelfile cycles continuation scan floor_bench)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
endforeach()
