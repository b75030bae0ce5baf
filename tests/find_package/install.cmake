# Included by the cmake -P scripts of the ctests that build against an installed hybridgait
# (find_package_consumer, plugin_sdk): a fresh SCRATCH with the build of HYBRIDGAIT_BINARY_DIR
# installed into SCRATCH/prefix.
file(REMOVE_RECURSE ${SCRATCH})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${HYBRIDGAIT_BINARY_DIR} --prefix ${SCRATCH}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed (${rc})")
endif()
