# io: results as JSON and CSV (written atomically), and strict parsing of NAME=VALUE input.
# io may link every other layer; the parts that format a layer's results are built when that layer
# exists in this tree.
find_package(nlohmann_json 3.10 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)  # study files; Debian ships a CMake config (shared library)

set(_io_sources src/atomic_file.cc src/csv.cc src/json.cc src/assignments.cc src/study.cc
                 src/plot.cc src/report.cc)  # the plot style; the study report page
set(_io_layers hybridgait::core)
if(TARGET hybridgait_sim)
  list(APPEND _io_sources src/simulation_json.cc)
  list(APPEND _io_sources src/model_inputs.cc)  # MODEL, --set, --init, the integrator settings
  # animations of a gait: scene, SVG / HTML / RGB frames, ffmpeg encoding
  list(APPEND _io_sources src/animation_scene.cc src/animation_output.cc src/animation_write.cc)
  list(APPEND _io_layers hybridgait::sim)
endif()
if(TARGET hybridgait_cycles)
  list(APPEND _io_sources src/cycle_json.cc)  # limit cycles and Floquet multipliers
  list(APPEND _io_layers hybridgait::cycles)
endif()
if(TARGET hybridgait_optimize)
  list(APPEND _io_sources src/optimize_json.cc)  # optimization results
  list(APPEND _io_layers hybridgait::optimize)
endif()
if(TARGET hybridgait_scan)
  # sweeps, basins, orbit diagrams: JSON, CSV, SVG; the study's grid jobs (study_grid.h)
  list(APPEND _io_sources src/scan_output.cc src/study_grid.cc)
  list(APPEND _io_layers hybridgait::scan)
endif()
if(TARGET hybridgait_continuation)
  # continuation branches (hybridgait/io/branch_output.h): JSON, CSV, SVG
  list(APPEND _io_sources src/branch_json.cc src/branch_csv.cc src/branch_svg.cc)
  list(APPEND _io_layers hybridgait::continuation)
endif()

if(TARGET hybridgait_sim AND TARGET hybridgait_cycles AND TARGET hybridgait_continuation
   AND TARGET hybridgait_optimize)
  list(APPEND _io_sources src/jobs.cc)  # simulate, find_cycle, continue, optimize jobs (jobs.h)
  # the bifurcations job, its tree CSV and SVG (bifurcation_job.h)
  list(APPEND _io_sources src/bifurcation_job.cc src/bifurcation_diagram.cc)
  if(TARGET hybridgait_scan)
    list(APPEND _io_sources src/study_run.cc)  # the study runner (study_run.h)
  endif()
endif()

hybridgait_add_layer(io
  SOURCES ${_io_sources}
  PUBLIC_DEPENDS ${_io_layers} nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS tomlplusplus::tomlplusplus)
if(HYBRIDGAIT_UNITY_BUILD)
  set_target_properties(hybridgait_io PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 9)
endif()
