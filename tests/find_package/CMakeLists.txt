# A separate CMake project that uses an installed hybridgait through find_package(hybridgait), as a
# downstream user would. Built and run by the ctest "find_package_consumer" (tests/CMakeLists.txt).
cmake_minimum_required(VERSION 3.20)
project(hybridgait_consumer LANGUAGES CXX)
find_package(hybridgait REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE hybridgait::io hybridgait::models)  # io: the upper five layers
