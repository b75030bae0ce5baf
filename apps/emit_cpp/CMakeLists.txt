# hybridgait-emit-cpp FILE.toml --out DIR: a model file's expression graph as the C++ source of a
# plugin (hybridgait/modelfile/generated_model.h). Installed and exported as hybridgait::emit_cpp,
# which hybridgait_add_model(TARGET FILE.toml) runs at build time (cmake/HybridgaitPlugin.cmake).
hybridgait_add_executable(hybridgait_emit_cpp main.cc)
add_executable(hybridgait::emit_cpp ALIAS hybridgait_emit_cpp)
target_link_libraries(hybridgait_emit_cpp PRIVATE hybridgait::modelfile)
set_target_properties(hybridgait_emit_cpp PROPERTIES OUTPUT_NAME hybridgait-emit-cpp
                                                     EXPORT_NAME emit_cpp)
set_property(GLOBAL APPEND PROPERTY HYBRIDGAIT_EXPORTED_TARGETS hybridgait_emit_cpp)
