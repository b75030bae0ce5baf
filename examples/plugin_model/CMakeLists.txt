# A model of your own, outside hybridgait: a plugin built against an installed hybridgait.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/opt/hybridgait && cmake --build build
#   hybridgait find-cycle plugin_walker --plugin build/plugin_walker.so
cmake_minimum_required(VERSION 3.20)
project(plugin_walker LANGUAGES CXX)
find_package(hybridgait REQUIRED)
hybridgait_add_model(plugin_walker plugin_walker.cc)
