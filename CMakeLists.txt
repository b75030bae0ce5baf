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
# Unity builds: the layers, the test programs (four sources to a translation unit) and the command
# line (seven: CLI11 and nlohmann-json in every file). A cold build then parses the shared heavy
# headers (Eigen, Ceres' Jets, the layers' templates) once per batch instead of once per file, but
# an edit recompiles a whole batch. tools/build turns it on for its cold builds (CI); off for
# development with a compiler cache.
option(HYBRIDGAIT_UNITY_BUILD "Compile the layers, tests and command line as unity builds" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# C++17 for every target, also those that link no hybridgait library (a test of the binary alone):
# GCC 12 defaults to it, clang 14 to C++14.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(HybridgaitWarnings)
include(HybridgaitPlugin)  # hybridgait_add_model(), also installed with the package

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvodes nvecserial sunmatrixdense sunlinsoldense
             sunnonlinsolfixedpoint sunnonlinsolnewton)
find_package(Ceres 2.0 REQUIRED)
include(HybridgaitStaticCeresDeps)
hybridgait_link_ceres_deps_statically()
find_package(NLopt 2.6 REQUIRED)
find_package(spdlog 1.8 REQUIRED)

add_subdirectory(lib)
add_subdirectory(models)
if(HYBRIDGAIT_BUILD_APPS)
  find_package(CLI11 2.1 REQUIRED)
  add_subdirectory(apps)
endif()
# The Python module (python/): on by default when Python 3 (interpreter and development files) and
# pybind11 are found, in Release builds of the top-level project with the command line (it runs the
# subcommands' code). Off in sanitizer builds: loading the ASan runtime into python is not worth
# it. Python3_EXECUTABLE defaults to Debian's /usr/bin/python3, whose numpy/pytest the tests use.
set(_hybridgait_python_default OFF)
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the module")
endif()
if(HYBRIDGAIT_BUILD_APPS AND NOT HYBRIDGAIT_SANITIZE AND CMAKE_BUILD_TYPE STREQUAL "Release")
  find_package(Python3 3.7 COMPONENTS Interpreter Development.Module QUIET)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy" RESULT_VARIABLE _no_numpy
                    OUTPUT_QUIET ERROR_QUIET)
    if(_no_numpy)
      message(STATUS "hybridgait: Python module off: ${Python3_EXECUTABLE} has no numpy")
    else()
      set(_hybridgait_python_default ON)
    endif()
  endif()
endif()
option(HYBRIDGAIT_PYTHON "Build the Python module hybridgait (pybind11)" ${_hybridgait_python_default})
if(HYBRIDGAIT_PYTHON AND (HYBRIDGAIT_SANITIZE OR NOT HYBRIDGAIT_BUILD_APPS))
  message(STATUS "hybridgait: Python module off (needs HYBRIDGAIT_BUILD_APPS, not with HYBRIDGAIT_SANITIZE)")
  set(HYBRIDGAIT_PYTHON OFF CACHE BOOL "Build the Python module hybridgait (pybind11)" FORCE)
endif()
if(HYBRIDGAIT_PYTHON)
  add_subdirectory(python)
endif()
if(HYBRIDGAIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(HybridgaitInstall)
