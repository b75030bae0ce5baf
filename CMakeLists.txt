cmake_minimum_required(VERSION 3.20)
project(hybridgait VERSION 0.1.0 LANGUAGES CXX)

# Tests, benchmarks and the command-line tool are built by default only when hybridgait is the
# top-level project (as spdlog does), so that add_subdirectory() users get just the libraries.
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(HYBRIDGAIT_MASTER_PROJECT ON)
else()
  set(HYBRIDGAIT_MASTER_PROJECT OFF)
endif()

option(HYBRIDGAIT_BUILD_TESTS "Build the test suite" ${HYBRIDGAIT_MASTER_PROJECT})
option(HYBRIDGAIT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${HYBRIDGAIT_MASTER_PROJECT})
option(HYBRIDGAIT_BUILD_APPS "Build the hybridgait command-line tool" ${HYBRIDGAIT_MASTER_PROJECT})
option(HYBRIDGAIT_WERROR "Treat warnings in hybridgait's own code as errors" ON)
option(HYBRIDGAIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(HybridgaitWarnings)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvodes nvecserial sunmatrixdense sunlinsoldense
             sunnonlinsolfixedpoint sunnonlinsolnewton)
find_package(Ceres 2.0 REQUIRED)
find_package(NLopt 2.6 REQUIRED)
find_package(spdlog 1.8 REQUIRED)

add_subdirectory(lib)
add_subdirectory(models)
if(HYBRIDGAIT_BUILD_APPS)
  find_package(CLI11 2.1 REQUIRED)
  add_subdirectory(apps)
endif()
if(HYBRIDGAIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(HybridgaitInstall)
