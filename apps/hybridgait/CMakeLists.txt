# The hybridgait command line: one executable, one source file per subcommand.
#
# To add a subcommand: write cmd_<name>.cc defining
#   namespace hybridgait::cli::cmd_<name> { void Register(CLI::App& parent, CommandList& commands); }
# and add one line below: hybridgait_cli_subcommand(<name>).
set(_cli_sources command_line.cc common.cc
                 cli_fields.cc)  # the flags of the job fields, jobs/job_fields.h
set(_cli_registrations "")

function(hybridgait_cli_subcommand name)
  set(_cli_sources ${_cli_sources} cmd_${name}.cc PARENT_SCOPE)
  set(_cli_registrations "${_cli_registrations}HYBRIDGAIT_SUBCOMMAND(${name})\n" PARENT_SCOPE)
endfunction()

hybridgait_cli_subcommand(models)
hybridgait_cli_subcommand(check_model)  # the model contract, poincare/model_check.h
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
  # MPI's headers only, no link: study_mpi.cc opens libmpi with dlopen when mpirun started the
  # process, so that no other start loads Open MPI's nine shared libraries. It opens the file the
  # library's link resolves to (Debian's libmpi.so is a link into the system's library directory)
  # and, where that path is gone, the library's soname (libmpi.so.40 from libmpi.so.40.30.4).
  set(_mpi_library "${MPI_mpi_LIBRARY}")
  if(NOT _mpi_library)
    foreach(_lib IN LISTS MPI_CXX_LIBRARIES)
      if(_lib MATCHES "libmpi\\.so")
        set(_mpi_library "${_lib}")
      endif()
    endforeach()
  endif()
  file(REAL_PATH "${_mpi_library}" _mpi_library)
  get_filename_component(_mpi_soname "${_mpi_library}" NAME)
  string(REGEX REPLACE "^(lib[^.]+\\.so\\.[0-9]+).*" "\\1" _mpi_soname "${_mpi_soname}")
  set_property(SOURCE study_mpi.cc APPEND PROPERTY COMPILE_DEFINITIONS
               HYBRIDGAIT_MPI_LIBRARY="${_mpi_library}" HYBRIDGAIT_MPI_SONAME="${_mpi_soname}")
  target_include_directories(hybridgait_cli SYSTEM PRIVATE ${MPI_CXX_INCLUDE_DIRS})
  target_link_libraries(hybridgait_cli PRIVATE ${CMAKE_DL_LIBS})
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
# Installed and exported as hybridgait::cli, the command that hybridgait_add_model_test (a plugin's
# contract test: hybridgait check-model) runs (cmake/HybridgaitPlugin.cmake).
add_executable(hybridgait::cli ALIAS hybridgait)
set_target_properties(hybridgait PROPERTIES EXPORT_NAME cli)
set_property(GLOBAL APPEND PROPERTY HYBRIDGAIT_EXPORTED_TARGETS hybridgait)
