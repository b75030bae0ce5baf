# A plugin whose hand-written flow Jacobian is wrong, with its contract test (which must fail).
cmake_minimum_required(VERSION 3.20)
project(hand_walker LANGUAGES CXX)
find_package(hybridgait REQUIRED)
hybridgait_add_model(hand_walker hand_walker.cc)
enable_testing()
hybridgait_add_model_test(hand_walker hand_walker)
