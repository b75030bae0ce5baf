# The Bounding Quadruped at its floor (quadruped_floor.h): its dynamics terms are generated at
# build time by tools/gen_quadruped_floor.py (sympy); without sympy the floor's test and benchmark
# are left out.
set(_floor_python ${Python3_EXECUTABLE})
if(NOT _floor_python)
  set(_floor_python python3)
endif()
execute_process(COMMAND ${_floor_python} -c "import sympy" RESULT_VARIABLE _floor_no_sympy
                OUTPUT_QUIET ERROR_QUIET)
if(_floor_no_sympy)
  message(STATUS "hybridgait: the quadruped floor (tests/bench/quadruped_floor.h) is off: "
                 "${_floor_python} has no sympy (Debian: python3-sympy)")
  return()
endif()
set(_floor_dir ${CMAKE_CURRENT_BINARY_DIR}/quadruped_floor)
add_custom_command(
  OUTPUT ${_floor_dir}/quadruped_floor_terms.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_floor_dir}
  COMMAND ${_floor_python} ${PROJECT_SOURCE_DIR}/tools/gen_quadruped_floor.py
          ${_floor_dir}/quadruped_floor_terms.h
  DEPENDS ${PROJECT_SOURCE_DIR}/tools/gen_quadruped_floor.py
  COMMENT "Generating the quadruped floor's dynamics terms (sympy)")
add_custom_target(quadruped_floor_terms DEPENDS ${_floor_dir}/quadruped_floor_terms.h)

set(HYBRIDGAIT_FLOOR_DIR ${_floor_dir})
function(hybridgait_use_floor target)
  add_dependencies(${target} quadruped_floor_terms)
  target_include_directories(${target} PRIVATE ${HYBRIDGAIT_FLOOR_DIR} ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
endfunction()

hybridgait_add_gtest(quadruped_floor_test OPTIMIZED
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/quadruped_floor_test.cc
  LIBS hybridgait::sim hybridgait::models SUNDIALS::cvodes SUNDIALS::nvecserial
       SUNDIALS::sunnonlinsolfixedpoint)
hybridgait_use_floor(quadruped_floor_test)
