# jobs: what every command and study job starts from (model_inputs.h: MODEL, --set, --init, the
# integrator settings) and the typed jobs (jobs.h: simulate, find_cycle, continue, optimize
# described, resolved once, run and written).
hybridgait_add_layer(jobs
  SOURCES src/model_inputs.cc src/jobs.cc src/curve_job.cc src/bifurcation_job.cc
          src/bifurcation_diagram.cc src/progress_lines.cc src/optimal_gaits_job.cc
  PUBLIC_DEPENDS hybridgait::pictures)
