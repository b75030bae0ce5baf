# ctest python_install: `cmake --install` of the python component into a scratch prefix, then the
# package imported from there (not from the build tree) and one call run.
file(REMOVE_RECURSE ${SCRATCH})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${SCRATCH}
                        --component python
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "cmake --install --component python failed (${rc})")
endif()
set(site ${SCRATCH}/${INSTALL_DIR})
if(IS_ABSOLUTE ${INSTALL_DIR})
  set(site ${INSTALL_DIR})
endif()
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${site} ${PYTHON} -c
          "import hybridgait, os, sys; assert os.path.realpath(hybridgait.__file__).startswith(os.path.realpath(sys.argv[1])), hybridgait.__file__; c = hybridgait.find_cycle('rimless_wheel'); assert c.converged; print('installed package OK:', hybridgait.__file__)"
          ${site}
  WORKING_DIRECTORY ${SCRATCH}
  RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the installed package does not import or run (${rc})")
endif()
