# The built-in models, one folder each (model code, README with equations and sources), and the
# registry that names them (BuiltinModels()).
add_library(hybridgait_models
  builtin_models.cc
  bouncing_ball/bouncing_ball.cc
  rimless_wheel/rimless_wheel.cc
  simplest_walker/simplest_walker.cc
  passive_biped/passive_biped.cc
  passive_biped/passive_biped_jacobians.cc
  compass_gait/compass_gait.cc
  compass_gait/compass_gait_jacobians.cc
  bounding_quadruped/bounding_quadruped.cc
  bounding_quadruped/bounding_quadruped_jacobians.cc
  actuated_biped/actuated_biped.cc
  actuated_biped/actuated_biped_jacobians.cc
  # pictures (hybridgait/core/drawing.h), one per model, named in drawings.cc
  drawings.cc
  bouncing_ball/bouncing_ball_drawing.cc
  rimless_wheel/rimless_wheel_drawing.cc
  simplest_walker/simplest_walker_drawing.cc
  passive_biped/passive_biped_drawing.cc
  compass_gait/compass_gait_drawing.cc
  bounding_quadruped/bounding_quadruped_drawing.cc
  actuated_biped/actuated_biped_drawing.cc
)
add_library(hybridgait::models ALIAS hybridgait_models)
# The multibody mechanisms' dynamics generated at build time from their kinematics
# (multibody/generated.h; the mechanisms are listed in codegen/generate_dynamics.cc). The
# generated file goes to the build directory only.
hybridgait_add_executable(hybridgait_generate_dynamics codegen/generate_dynamics.cc)
target_include_directories(hybridgait_generate_dynamics PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/lib/multibody/codegen/include)
target_link_libraries(hybridgait_generate_dynamics PRIVATE hybridgait::multibody)
hybridgait_sanitize_at_o0(hybridgait_generate_dynamics)
# generated_dynamics.cc (the Jet path of every mechanism) is compiled as a source; each
# mechanism's double path, generated_<stem>.inc, is included by the model's *_jacobians.cc (the
# translation unit of its flow and guards), so that it inlines into them.
set(hybridgait_generated_double)
foreach(stem passive_biped_stance actuated_biped_stance bounding_quadruped compass_gait_stance)
  list(APPEND hybridgait_generated_double ${CMAKE_CURRENT_BINARY_DIR}/generated_${stem}.inc)
endforeach()
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated_dynamics.cc
                          ${hybridgait_generated_double}
  COMMAND hybridgait_generate_dynamics ${CMAKE_CURRENT_BINARY_DIR}
  DEPENDS hybridgait_generate_dynamics
  COMMENT "Generating the multibody mechanisms' dynamics"
  VERBATIM)
target_sources(hybridgait_models PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated_dynamics.cc
                                         ${hybridgait_generated_double})
target_include_directories(hybridgait_models PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
# Position-independent code lets the compiler inline a function with external linkage (the
# generated double path, defined in the *_jacobians.cc that includes it) only if it may assume that
# no other definition interposes it at run time, which holds for this library.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(hybridgait_models PRIVATE -fno-semantic-interposition)
endif()
set_target_properties(hybridgait_models PROPERTIES EXPORT_NAME models OUTPUT_NAME hybridgait_models)
target_compile_features(hybridgait_models PUBLIC cxx_std_17)
target_include_directories(hybridgait_models PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/hybridgait/models>)
target_link_libraries(hybridgait_models PUBLIC hybridgait::core)
if(TARGET hybridgait_multibody)
  target_link_libraries(hybridgait_models PUBLIC hybridgait::multibody)
endif()
hybridgait_set_warnings(hybridgait_models)
# The multibody models' exact-Jacobian instantiations (ModelImpl's ceres::Jet path, *_jacobians.cc)
# are the heaviest sources of the tree. In sanitizer builds they are compiled without
# instrumentation (-fno-sanitize=all: 155 -> 70 s CPU for actuated_biped_jacobians.cc, BENCHMARKS.md
# "Build and CI time"): they are the same templated model code as the double path in each model's
# .cc, which is instrumented, evaluated on ceres::Jet instead of double.
if(HYBRIDGAIT_SANITIZE)
  set_source_files_properties(
    passive_biped/passive_biped_jacobians.cc compass_gait/compass_gait_jacobians.cc
    bounding_quadruped/bounding_quadruped_jacobians.cc actuated_biped/actuated_biped_jacobians.cc
    PROPERTIES COMPILE_OPTIONS -fno-sanitize=all)
endif()
set_property(GLOBAL APPEND PROPERTY HYBRIDGAIT_EXPORTED_TARGETS hybridgait_models)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hybridgait/models
        FILES_MATCHING PATTERN "*.h")
