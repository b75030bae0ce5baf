# The hybridgait command line: one executable, one source file per subcommand.
#
# To add a subcommand: write cmd_<name>.cc defining
#   namespace hybridgait::cli::cmd_<name> { void Register(CLI::App& parent, CommandList& commands); }
# and add one line below: hybridgait_cli_subcommand(<name>).
set(_cli_sources command_line.cc common.cc integrator_flags.cc  # --rtol, --atol, --t-max
                 study_report.cc)  # the study's index.html
set(_cli_registrations "")

function(hybridgait_cli_subcommand name)
  set(_cli_sources ${_cli_sources} cmd_${name}.cc PARENT_SCOPE)
  set(_cli_registrations "${_cli_registrations}HYBRIDGAIT_SUBCOMMAND(${name})\n" PARENT_SCOPE)
endfunction()

hybridgait_cli_subcommand(models)
hybridgait_cli_subcommand(simulate)
hybridgait_cli_subcommand(find_cycle)
hybridgait_cli_subcommand(continue)
hybridgait_cli_subcommand(optimize)
hybridgait_cli_subcommand(bifurcations)  # the tree of branches, jobs/bifurcation_job.h
hybridgait_cli_subcommand(curve)  # two-parameter bifurcation curves, jobs/curve_job.h
hybridgait_cli_subcommand(animate)  # the gait's stick figure, pictures/animation.h
hybridgait_cli_subcommand(study)  # the four above, grids
# Grid points over MPI ranks (mpirun -np N hybridgait study FILE) where Open MPI is installed. The
# exchange stays here, not in the study layer, so that the library does not link MPI: the study
# layer's grid runner takes it as callbacks (hybridgait/study/study_grid.h, GridJobRun).
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND AND NOT HYBRIDGAIT_NO_MPI)
  list(APPEND _cli_sources study_mpi.cc)
  set(HYBRIDGAIT_CLI_MPI ON CACHE INTERNAL "the CLI runs studies over MPI ranks")
else()
  list(APPEND _cli_sources study_mpi_none.cc)
  set(HYBRIDGAIT_CLI_MPI OFF CACHE INTERNAL "the CLI runs studies over MPI ranks")
endif()

# subcommands.inc: one HYBRIDGAIT_SUBCOMMAND(name) line per subcommand, in the order above.
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/subcommands.inc
     CONTENT "${_cli_registrations}")

# The command line as a library (RunCommandLine, command_line.h), so that tests run it in-process;
# the executable is main.cc around it.
add_library(hybridgait_cli STATIC ${_cli_sources})
target_include_directories(hybridgait_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                          PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# `hybridgait --version` prints the project's version.
set_property(SOURCE command_line.cc APPEND PROPERTY COMPILE_DEFINITIONS
             HYBRIDGAIT_VERSION="${PROJECT_VERSION}")
target_link_libraries(hybridgait_cli PUBLIC hybridgait::study hybridgait::models CLI11::CLI11)
if(HYBRIDGAIT_CLI_MPI)
  # MPI's C library only (study_mpi.cc skips the C++ bindings): no libmpi_cxx to load at start-up.
  # Each by the file its link resolves to: Debian's libmpi.so is a link from Open MPI's own
  # directory into the system's library directory, and linked by the link's path CMake gives the
  # executable a RUNPATH to Open MPI's directory. The loader then searches it, and its four
  # glibc-hwcaps subdirectories, for every one of the executable's 39 libraries before the system
  # directory: about 200 failed opens at every start (strace -c of a start).
  set(_mpi_c_libraries)
  foreach(_lib IN LISTS MPI_CXX_LIBRARIES)
    if(NOT _lib MATCHES "mpi_cxx")
      file(REAL_PATH "${_lib}" _real)
      list(APPEND _mpi_c_libraries "${_real}")
    endif()
  endforeach()
  target_include_directories(hybridgait_cli SYSTEM PRIVATE ${MPI_CXX_INCLUDE_DIRS})
  target_compile_options(hybridgait_cli PRIVATE ${MPI_CXX_COMPILE_OPTIONS})
  target_link_libraries(hybridgait_cli PRIVATE ${_mpi_c_libraries} ${MPI_CXX_LINK_FLAGS})
endif()
hybridgait_set_warnings(hybridgait_cli)
if(HYBRIDGAIT_UNITY_BUILD)
  set_target_properties(hybridgait_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 7)
endif()
hybridgait_add_executable(hybridgait main.cc)
target_link_libraries(hybridgait PRIVATE hybridgait_cli)
# Ceres' sparse-algebra chain from its archives (cmake/HybridgaitStaticCeresDeps.cmake): 11 fewer
# shared libraries to load and relocate at every start.
set_target_properties(hybridgait PROPERTIES HYBRIDGAIT_LINK_CERES_ARCHIVES ON)
hybridgait_sanitize_at_o0(hybridgait_cli hybridgait)  # option parsing and dispatch
install(TARGETS hybridgait RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
