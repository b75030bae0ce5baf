# Model files: planar legged systems described in TOML, read at run time into hybrid models whose
# equations come from an expression graph with symbolic derivatives.
find_package(tomlplusplus 3 REQUIRED)
hybridgait_add_layer(modelfile
  SOURCES src/drawing_section.cc src/expression.cc src/file_model.cc src/fourier_nodes.cc src/generated_model.cc
          src/joint_tree.cc src/model_file.cc src/parameter_conditions.cc
  PUBLIC_DEPENDS hybridgait::core
  PRIVATE_DEPENDS tomlplusplus::tomlplusplus)
