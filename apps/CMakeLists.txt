add_subdirectory(hybridgait)
add_subdirectory(emit_cpp)  # hybridgait-emit-cpp: a model file as a plugin source
