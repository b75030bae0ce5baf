# Unit tests of the text, results and study layers, and smoke tests of the hybridgait command line
# that run the real binary.
hybridgait_add_gtest(io_test SOURCES io_test.cc LIBS hybridgait::study)
# The job fields' declarations (hybridgait/jobs/job_fields.h).
hybridgait_add_gtest(job_fields_test SOURCES job_fields_test.cc LIBS hybridgait::jobs)

if(HYBRIDGAIT_BUILD_APPS)
  find_package(nlohmann_json 3.10 REQUIRED)
  hybridgait_add_gtest(cli_test SOURCES cli_test.cc hardening_test.cc fuzz_test.cc cli_fields_test.cc
                       LIBS hybridgait_cli hybridgait::models nlohmann_json::nlohmann_json
                       hybridgait_test_run_command)
  target_compile_definitions(cli_test PRIVATE HYBRIDGAIT_CLI_PATH="$<TARGET_FILE:hybridgait>"
                             HYBRIDGAIT_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus")
  add_dependencies(cli_test hybridgait)
  # Study files: parser tests, every file in studies/, and `hybridgait study` end to end.
  hybridgait_add_gtest(study_test SOURCES study_test.cc
                       LIBS hybridgait::study hybridgait::models nlohmann_json::nlohmann_json
                            hybridgait_test_run_command)
  target_compile_definitions(study_test PRIVATE HYBRIDGAIT_CLI_PATH="$<TARGET_FILE:hybridgait>"
                             HYBRIDGAIT_STUDIES_DIR="${PROJECT_SOURCE_DIR}/studies")
  add_dependencies(study_test hybridgait)
  hybridgait_regex_tests(cli_test study_test)
endif()

# A grid study on 2 MPI ranks against 1 process, byte for byte (where the CLI is built with MPI).
if(HYBRIDGAIT_BUILD_APPS AND HYBRIDGAIT_CLI_MPI AND MPIEXEC_EXECUTABLE)
  add_test(NAME mpi_study_two_ranks
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_study_test.sh ${MPIEXEC_EXECUTABLE}
                   $<TARGET_FILE:hybridgait> ${CMAKE_CURRENT_SOURCE_DIR}/mpi_grid_study.toml)
endif()

# Outside mpirun the executable loads none of MPI's libraries (study_mpi.cc opens them under
# mpirun only).
if(HYBRIDGAIT_BUILD_APPS)
  add_test(NAME cli_no_mpi_at_start
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/no_mpi_at_start.sh $<TARGET_FILE:hybridgait>)
endif()
