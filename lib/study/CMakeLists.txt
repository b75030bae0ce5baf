# study: study files (TOML) read into typed jobs, the study runner (jobs in order, starts from
# typed results) and the grid-job runner (sweep, basin, orbit_diagram: checkpoint, resume, the
# split of the points over processes through callbacks; the MPI exchange itself is the caller's).
find_package(tomlplusplus 3 REQUIRED)  # Debian ships a CMake config (shared library)
hybridgait_add_layer(study
  SOURCES src/study.cc src/study_grid.cc src/grid_progress.cc src/study_run.cc
          src/study_report.cc src/study_folder.cc
  PUBLIC_DEPENDS hybridgait::jobs
  PRIVATE_DEPENDS tomlplusplus::tomlplusplus hybridgait::modelfile)  # the report: a model file's drawing
