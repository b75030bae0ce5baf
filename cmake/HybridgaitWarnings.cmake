# hybridgait_set_warnings(<target>): strict warnings for hybridgait's own code; dependencies are
# included as SYSTEM headers by their imported targets, so their warnings do not count.
function(hybridgait_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Woverloaded-virtual
                                           -Wnull-dereference -Wimplicit-fallthrough)
  if(HYBRIDGAIT_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(HYBRIDGAIT_SANITIZE)
    # -O1 -g1 (after the build type's flags, so they win): ASan's recommended optimisation and line
    # tables for its reports, at half the compile time of -O2 -g on the Ceres- and Jet-heavy
    # sources (BENCHMARKS.md "Build and CI time").
    target_compile_options(${target} PRIVATE -O1 -g1 -fsanitize=address,undefined
                                             -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# hybridgait_sanitize_at_o0(<target>...): in sanitizer builds, compile these targets at -O0
# instead of -O1. For code whose speed the tests do not depend on (the command line, most test
# programs): ASan and UBSan work at any level, and -O0 halves their compile time under the
# sanitizers (tests/cli/study_test.cc: 49 -> 22 s CPU). The numerical libraries and models keep -O1.
function(hybridgait_sanitize_at_o0)
  if(HYBRIDGAIT_SANITIZE)
    foreach(t IN LISTS ARGN)
      target_compile_options(${t} PRIVATE -O0)
    endforeach()
  endif()
endfunction()

# hybridgait_unity_build(<target>): with HYBRIDGAIT_UNITY_BUILD, the target's sources compile four
# to a translation unit, so the headers they share (Eigen, Ceres' Jets, the layers' templates) are
# parsed once per batch instead of once per file. So that any files of a target can share a unit,
# a source keeps its file-local names in a namespace named after the file (tree_test.cc: namespace
# tree_test), where they cannot clash with another file's.
# GCC's -Wsubobject-linkage, meant for a header's class deriving from an anonymous-namespace type,
# also fires for a source file included into its unit, so it is off for unity targets.
function(hybridgait_unity_build target)
  if(HYBRIDGAIT_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-subobject-linkage)
    endif()
  endif()
endfunction()

# hybridgait_add_layer(<layer> SOURCES ... DEPENDS ...): one library per layer, exported as
# hybridgait::<layer>, with public headers under lib/<layer>/include/hybridgait/<layer>/.
function(hybridgait_add_layer layer)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(hybridgait_${layer} ${ARG_SOURCES})
  add_library(hybridgait::${layer} ALIAS hybridgait_${layer})
  set_target_properties(hybridgait_${layer} PROPERTIES EXPORT_NAME ${layer}
                                                       OUTPUT_NAME hybridgait_${layer})
  target_compile_features(hybridgait_${layer} PUBLIC cxx_std_17)
  target_include_directories(hybridgait_${layer} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(hybridgait_${layer} PUBLIC ${ARG_PUBLIC_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
  hybridgait_set_warnings(hybridgait_${layer})
  hybridgait_unity_build(hybridgait_${layer})
  set_property(GLOBAL APPEND PROPERTY HYBRIDGAIT_EXPORTED_TARGETS hybridgait_${layer})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# Executables and tests get the same warnings and sanitizers as the libraries.
function(hybridgait_add_executable target)
  add_executable(${target} ${ARGN})
  hybridgait_set_warnings(${target})
endfunction()
