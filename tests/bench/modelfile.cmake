# Model files: one stride of each file twin against its built-in and its generated plugin, and the
# cost of loading one.
hybridgait_add_benchmark(modelfile_bench SOURCES ${CMAKE_CURRENT_LIST_DIR}/modelfile_bench.cc
  LIBS hybridgait::models hybridgait::sim)
target_compile_definitions(modelfile_bench PRIVATE HYBRIDGAIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The generated plugins of tests/modelfile (compass_gait_generated, bounding_quadruped_generated).
hybridgait_use_generated_models(modelfile_bench)
