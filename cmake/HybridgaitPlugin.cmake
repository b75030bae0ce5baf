# hybridgait_add_model(<target> <source>...): a plugin of models (hybridgait/core/plugin.h), built
# as a MODULE library <target>.so that `hybridgait ... --plugin <target>.so`, a study's
# `plugins`, HYBRIDGAIT_PLUGIN_PATH and Python's hybridgait.load_plugin() load.
#
# The plugin links hybridgait's static libraries (core and, where installed, multibody): it has
# its own copy of their code, so it is compiled with hidden visibility and linked with every symbol
# but its entry point kept local (--exclude-libs, a version script): none of its copies can
# interpose on the host's. It registers its models through the
# registrar the host passes to the entry point, never through a registry of its own copy. Every
# symbol must be resolved at link time (-z defs), so a missing library is a link error, not a
# failure when the plugin is loaded.
#
# A model file instead of sources, hybridgait_add_model(<target> FILE.toml): at build time
# hybridgait-emit-cpp (hybridgait::emit_cpp) writes the file's expression graph as C++ (the flow
# map, guards, impacts, jump maps and section in double and in the Jet type of the exact
# Jacobians) with the file's text and the entry point; the plugin registers the model under the
# file's [model] name (hybridgait/modelfile/generated_model.h). The file is found from the current
# source directory; editing it regenerates the source. One .toml per plugin, and no other sources.
function(hybridgait_add_model target)
  if(NOT ARGN)
    message(FATAL_ERROR "hybridgait_add_model(${target}): give the plugin's source files")
  endif()
  set(model_file "")
  foreach(source IN LISTS ARGN)
    if(source MATCHES "\\.toml$")
      list(LENGTH ARGN count)
      if(NOT count EQUAL 1)
        message(FATAL_ERROR "hybridgait_add_model(${target}): a model file is the plugin's only "
                            "source; give one .toml per plugin")
      endif()
      set(model_file ${source})
    endif()
  endforeach()
  if(model_file)
    if(NOT TARGET hybridgait::emit_cpp OR NOT TARGET hybridgait::modelfile)
      message(FATAL_ERROR "hybridgait_add_model(${target} ${model_file}): this hybridgait has no "
                          "hybridgait-emit-cpp or no modelfile library; install it with its "
                          "command line (HYBRIDGAIT_BUILD_APPS)")
    endif()
    get_filename_component(model_path ${model_file} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
    get_filename_component(stem ${model_file} NAME_WE)
    set(dir ${CMAKE_CURRENT_BINARY_DIR}/hybridgait_generated/${target})
    add_custom_command(OUTPUT ${dir}/${stem}.cc
      COMMAND hybridgait::emit_cpp ${model_path} --out ${dir} --name ${target}
      DEPENDS hybridgait::emit_cpp ${model_path}
      COMMENT "Generating the model of ${model_file}"
      VERBATIM)
    add_library(${target} MODULE ${dir}/${stem}.cc)
    target_link_libraries(${target} PRIVATE hybridgait::modelfile)
  else()
    add_library(${target} MODULE ${ARGN})
  endif()
  target_link_libraries(${target} PRIVATE hybridgait::core)
  if(TARGET hybridgait::multibody)
    target_link_libraries(${target} PRIVATE hybridgait::multibody)
  endif()
  target_compile_features(${target} PRIVATE cxx_std_17)
  set_target_properties(${target} PROPERTIES
    PREFIX ""                       # <target>.so, the name users pass to --plugin
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    # The entry point is the only global symbol: the archives' symbols are local
    # (--exclude-libs), and so are the C++ standard library's templates instantiated in the plugin,
    # which hidden visibility leaves global (the version script).
    set(exports ${CMAKE_CURRENT_BINARY_DIR}/${target}_exports.map)
    file(WRITE ${exports} "{\n  global: hybridgait_plugin_v1;\n  local: *;\n};\n")
    target_link_options(${target} PRIVATE "LINKER:--exclude-libs,ALL"
                                          "LINKER:--version-script=${exports}")
    set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${exports})
    # (Not in hybridgait's own sanitizer builds: clang leaves the sanitizer runtime of a shared
    # library to the executable that loads it.)
    if(NOT HYBRIDGAIT_SANITIZE)
      target_link_options(${target} PRIVATE "LINKER:-z,defs")
    endif()
  endif()
endfunction()

# hybridgait_add_model_test(<target> <model>): a ctest, <target>_check_<model>, that runs the
# installed command's model contract on the plugin's model: `hybridgait check-model <model>
# --plugin <target>.so` (layouts, defaults, exact derivatives against central differences, jump
# maps on the section, event directions, one stride; docs/model_authors_guide.md). <model> may be
# a model file FILE.toml instead of a name (found from the current source directory), checked with
# the plugin loaded. The test fails, naming the failing checks and their fixes, when the model
# breaks the contract. Call enable_testing() (or include(CTest)) in the project first.
function(hybridgait_add_model_test target model)
  if(NOT TARGET ${target})
    message(FATAL_ERROR "hybridgait_add_model_test(${target} ${model}): ${target} is not a "
                        "target; call hybridgait_add_model(${target} ...) first")
  endif()
  if(NOT TARGET hybridgait::cli)
    message(FATAL_ERROR "hybridgait_add_model_test(${target} ${model}): this hybridgait has no "
                        "command line (hybridgait::cli); install it with HYBRIDGAIT_BUILD_APPS")
  endif()
  set(name ${model})
  if(model MATCHES "\\.toml$")
    get_filename_component(model ${model} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
    get_filename_component(name ${model} NAME_WE)
  endif()
  add_test(NAME ${target}_check_${name}
           COMMAND hybridgait::cli check-model ${model} --plugin $<TARGET_FILE:${target}>)
endfunction()

# hybridgait_generate_dynamics(<target> MECHANISM <C++ name> HEADER <header> STEM <stem>): the
# same generated double-precision dynamics for a plugin's multibody mechanism as a built-in model
# gets (hybridgait/multibody/generated.h). HEADER (found from the current source directory)
# defines the mechanism and names it with HYBRIDGAIT_MULTIBODY_GENERATED(MECHANISM); the
# translation unit of <target> that instantiates the model's ModelImpl includes
# "generated_<stem>.inc" (the double path, inlined into the flow); generated_dynamics.cc (the Jet
# path) becomes a source of <target>. At build time a small program is compiled from HEADER and
# the installed tracer (hybridgait/multibody/codegen/generate.h) and writes both files into the
# build directory; it stops with an error naming the mechanism if the kinematics cannot be traced
# (combine parameters with the kinematics' scalar, docs/model_authors_guide.md).
function(hybridgait_generate_dynamics target)
  cmake_parse_arguments(ARG "" "MECHANISM;HEADER;STEM" "" ${ARGN})
  foreach(key MECHANISM HEADER STEM)
    if(NOT ARG_${key})
      message(FATAL_ERROR "hybridgait_generate_dynamics(${target}): ${key} is required")
    endif()
  endforeach()
  if(NOT ARG_STEM MATCHES "^[A-Za-z0-9_]+$")
    message(FATAL_ERROR "hybridgait_generate_dynamics(${target}): STEM '${ARG_STEM}' must be "
                        "letters, digits and '_' (it names generated_<stem>.inc)")
  endif()
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/hybridgait_generated/${ARG_STEM})
  file(MAKE_DIRECTORY ${dir})
  set(generator ${target}_generate_${ARG_STEM})
  file(CONFIGURE OUTPUT ${dir}/generate.cc @ONLY CONTENT [=[
// Generated by hybridgait_generate_dynamics (HybridgaitPlugin.cmake): the generator of
// @ARG_MECHANISM@'s dynamics.
#include <exception>
#include <iostream>
#include <sstream>
#include <string>

#include "hybridgait/multibody/codegen/generate.h"
#include "@ARG_HEADER@"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: @generator@ OUTPUT_DIRECTORY\n";
    return 2;
  }
  std::ostringstream log;
  hybridgait::multibody::codegen::DynamicsGenerator generator("hybridgait_generate_dynamics");
  std::string error;
  try {
    generator.Add<@ARG_MECHANISM@>("@ARG_MECHANISM@", "@ARG_STEM@", "@ARG_HEADER@", log);
  } catch (const std::exception& e) {
    std::cerr << "@generator@: " << e.what() << "\n";
    return 1;
  }
  if (!generator.Write(argv[1], &error)) {
    std::cerr << "@generator@: " << error << "\n";
    return 1;
  }
  return 0;
}
]=])
  add_executable(${generator} ${dir}/generate.cc)
  target_link_libraries(${generator} PRIVATE hybridgait::multibody)
  target_include_directories(${generator} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(TARGET hybridgait_multibody)  # inside hybridgait's own tree: the tracer's headers
    target_include_directories(${generator} PRIVATE ${PROJECT_SOURCE_DIR}/lib/multibody/codegen/include)
  endif()
  target_compile_features(${generator} PRIVATE cxx_std_17)
  add_custom_command(OUTPUT ${dir}/generated_dynamics.cc ${dir}/generated_${ARG_STEM}.inc
    COMMAND ${generator} ${dir}
    DEPENDS ${generator}
    COMMENT "Generating the dynamics of ${ARG_MECHANISM}"
    VERBATIM)
  target_sources(${target} PRIVATE ${dir}/generated_dynamics.cc ${dir}/generated_${ARG_STEM}.inc)
  target_include_directories(${target} PRIVATE ${dir} ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()
