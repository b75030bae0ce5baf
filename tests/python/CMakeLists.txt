# pytest tests of the Python module (tests/python/test_*.py), one ctest per file, run by Debian's
# python3 with the package from the build tree and the hybridgait binary to compare against.
set(_env
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
  "HYBRIDGAIT_CLI=$<TARGET_FILE:hybridgait>"
  "HYBRIDGAIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "MPLBACKEND=Agg")
file(GLOB _python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(f IN LISTS _python_tests)
  get_filename_component(name ${f} NAME_WE)
  add_test(NAME python_${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${f}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_${name} PROPERTIES ENVIRONMENT "${_env}" TIMEOUT 300
                                                 LABELS python)
endforeach()
# Two threads against one: alone on the machine's cores, so that other tests do not take them.
set_tests_properties(python_test_threads PROPERTIES RUN_SERIAL ON)

add_test(NAME python_install
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/install_scratch
          -DINSTALL_DIR=${HYBRIDGAIT_PYTHON_INSTALL_DIR} -DPYTHON=${Python3_EXECUTABLE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_check.cmake)
set_tests_properties(python_install PROPERTIES TIMEOUT 120 LABELS python)
