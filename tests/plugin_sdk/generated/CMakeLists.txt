# Part of the ctest plugin_sdk: hybridgait_generate_dynamics against an installed hybridgait, on a
# pendulum small enough to build quickly.
cmake_minimum_required(VERSION 3.20)
project(generated_pendulum LANGUAGES CXX)
find_package(hybridgait REQUIRED)
add_executable(pendulum_check pendulum_check.cc)
target_link_libraries(pendulum_check PRIVATE hybridgait::multibody)
hybridgait_generate_dynamics(pendulum_check MECHANISM sdk_test::Pendulum HEADER pendulum.h
                             STEM pendulum)
