# A model of your own, outside hybridgait: a plugin built against an installed hybridgait.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/opt/hybridgait && cmake --build build
#   hybridgait find-cycle plugin_walker --plugin build/plugin_walker.so
cmake_minimum_required(VERSION 3.20)
project(plugin_walker LANGUAGES CXX)
find_package(hybridgait REQUIRED)
hybridgait_add_model(plugin_walker plugin_walker.cc)
# Its contract test: `ctest --test-dir build` runs `hybridgait check-model plugin_walker` with the
# plugin loaded (layouts, exact derivatives against central differences, jump maps, one stride).
enable_testing()
hybridgait_add_model_test(plugin_walker plugin_walker)
