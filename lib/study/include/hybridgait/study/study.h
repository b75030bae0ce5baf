// Study files: a model, its parameter and initial-state settings, integrator settings and a list of
// jobs (simulate, find_cycle, continue, optimize, sweep, basin, orbit_diagram, bifurcation_diagram,
// bifurcation_curve, optimal_gaits) run in order by
// `hybridgait study FILE.toml [--out DIR]` (the library's runner: hybridgait/study/study_run.h).
//
// Format (TOML 1.0; every key is optional unless marked required):
//
//   name = "passive_biped_slope"   # [A-Za-z0-9_-]+; default: the file name without .toml
//   description = "free text"
//   model = "passive_biped"        # required: a name from `hybridgait models`
//   plugins = ["my_models.so"]     # plugins to load first (paths relative to the study file);
//                                  #   the front ends load them (hybridgait/core/plugin_loader.h)
//   raw_init = false               # as --raw-init: keep [init] as given (no section completion)
//
//   [set]                          # parameters, as --set NAME=VALUE
//   slope = 0.0174533
//   [init]                         # continuous or discrete states, as --init NAME=VALUE
//   theta = 0.2
//   [integrator]                   # as --rtol, --atol, --t-max [model time], --method
//   rtol = 1e-10
//   atol = 1e-12
//   t_max = 10.0
//   method = "adams"               # adams | bdf | dopri5
//
//   [[jobs]]                       # one table per job, run in file order
//   kind = "find_cycle"            # required: simulate | find_cycle | continue | optimize
//   name = "cycle"                 # default: the kind (then kind_2, kind_3, ... for repeats)
//   start = "walk"                 # start from an earlier job's end state (see below)
//   start_point = 3                # start names a continue or sweep job: its point 3 (-1: the
//   start_near = 0.012             #   last), or the point with the parameter value nearest
//                                  #   (a sweep of two parameters: start_point only)
//   [jobs.set]                     # this job only: parameters in place of the study's [set]
//   [jobs.init]                    # this job only: states in place of [init] (not with start)
//   [jobs.integrator]              # this job only: rtol, atol, t_max, method in place of
//                                  #   [integrator]'s (written inline too: set = {slope = 0.01})
//   ...options of the kind, named as the subcommand's flags with '-' written '_', read into the
//   job layer's description of the kind (hybridgait/jobs/jobs.h), their numbers typed here and
//   ranged by the option schema (hybridgait/core/option_schema.h) when the job is checked
//   (CheckStudy), as on the command line, the message naming the value's line:
//   simulate:   strides (1..1000000), max_events (>= 1), output_interval (> 0)
//   find_cycle: free, periodic (arrays of state names), floquet ("fd" | "exact" | "none"),
//               fixed_period (bool),
//               strides (1..1000), max_iterations (1..10000), residual_tolerance (0, 1e-4]
//   continue:   param (required), to (required), from, step (> 0), max_step (> 0),
//               max_points (2..1000000), plot_y
//   bifurcation_diagram: a continue job's keys, and max_period (2..1024), max_depth (1..32),
//               switch_at (the first branch's period doubling or branch point to switch at)
//   bifurcation_curve: type (required: "fold" | "period_doubling" | "neimark_sacker"), param
//               (required), to (required), with (required: the second parameter), near (a value
//               of `with`: the bifurcation nearest it starts the curve), step, max_step,
//               max_points (2..1000000), as `hybridgait curve`'s flags
//   optimize:   vary (required, array of parameter names), objective (a stride output; default
//               "COT"), bounds (a table NAME = [LO, HI] per varied parameter), algorithm ("bobyqa",
//               "cobyla", "neldermead", "sbplx", "slsqp", "auglag"), max_evals (1..100000),
//               floquet ("fd" | "exact" | "none")
//   optimal_gaits: an optimize job's keys and along (required): {param = NAME, from = X, to = Y,
//               n = N} or {param = NAME, values = [...]} (at least two values; param not varied,
//               or "max_multiplier" for the bound), each value optimized from the last optimum
//
// Numbers may be written as TOML integers or floats; integer options must be integers. `start`
// names an earlier simulate job (its final state), find_cycle job (its periodic state), continue
// job (the state of the branch point chosen by start_point or start_near), optimize job (the
// optimized gait's periodic state) or sweep job (the cycle at the grid point chosen by start_point,
// index j * nx + i, or, for one swept parameter, by start_near); the job then starts from that
// state exactly instead of from [init], with the parameters that job ran with (for a branch point,
// the branch parameter at the point's value; for a sweep point, the swept parameters at its values;
// for an optimize job, its varied parameters at their optimized values), the job's own [jobs.set]
// applied on top. If that job did not succeed, or the branch or sweep has no such point (or no
// cycle there), the dependent job is skipped.
//
// ParseStudy checks the file: syntax, unknown keys, types, the grids' shapes, job names and
// starts, and, given a model registry, the model name and every parameter, state and
// free/periodic name; CheckStudy (hybridgait/study/study_run.h) then resolves every job once, which
// checks the values' ranges. Every error is one line "FILE:LINE: PATH: problem; fix" (LINE when
// toml++ knows it, PATH the TOML path such as jobs[1].strides, jobs counted from 0).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "hybridgait/core/declare_name_table.h"
#include "hybridgait/core/registry.h"
#include "hybridgait/jobs/bifurcation_job.h"
#include "hybridgait/jobs/curve_job.h"
#include "hybridgait/jobs/jobs.h"
#include "hybridgait/jobs/model_inputs.h"
#include "hybridgait/jobs/optimal_gaits_job.h"
#include "hybridgait/scan/basin.h"
#include "hybridgait/scan/orbit_diagram.h"
#include "hybridgait/scan/parallel.h"
#include "hybridgait/scan/sweep.h"

namespace hybridgait {

enum class StudyJobKind {
  kSimulate, kFindCycle, kContinue, kOptimize, kSweep, kBasin, kOrbitDiagram,
  kBifurcationDiagram,  // the tree of branches (hybridgait/jobs/bifurcation_job.h)
  kBifurcationCurve,    // a bifurcation in two parameters (hybridgait/jobs/curve_job.h)
  kOptimalGaits,        // optimize along a parameter (hybridgait/jobs/optimal_gaits_job.h)
};

// The value of `kind` in a study file.
inline constexpr NamedValue<StudyJobKind> kStudyJobKindNames[] = {
    {StudyJobKind::kSimulate, "simulate"},
    {StudyJobKind::kFindCycle, "find_cycle"},
    {StudyJobKind::kContinue, "continue"},
    {StudyJobKind::kOptimize, "optimize"},
    {StudyJobKind::kSweep, "sweep"},
    {StudyJobKind::kBasin, "basin"},
    {StudyJobKind::kOrbitDiagram, "orbit_diagram"},
    {StudyJobKind::kBifurcationDiagram, "bifurcation_diagram"},
    {StudyJobKind::kBifurcationCurve, "bifurcation_curve"},
    {StudyJobKind::kOptimalGaits, "optimal_gaits"},
};
HYBRIDGAIT_NAME_TABLE(StudyJobKind, kStudyJobKinds, "job kind", kStudyJobKindNames);

// A study's or a job's [integrator] table: the command line's integrator flags (with the places
// of the values given, for messages).
using StudyIntegrator = IntegratorFlags;

// A grid job's own description (sweep, basin, orbit_diagram), run by the grid runner
// (hybridgait/study/study_grid.h). Unset options take the scan layer's defaults; their ranges are
// checked there (CheckGridJob), named at their places.
struct GridJob {
  // The grid axes x (and y), values resolved from a range or list by the reader (the grid's
  // shape and size are checked there, before anything is allocated for it).
  struct Axis {
    std::string name;            // a parameter (sweep, orbit_diagram) or a section state (basin)
    std::vector<double> values;  // the axis' values in order (basin: empty unless from a list)
    double from = 0, to = 0;     // a range's ends (basin: offsets when `relative`)
    int n = 0;                   // a range's count
    std::string where;           // "FILE:LINE: jobs[K].x"
  };
  std::vector<Axis> axes;
  long max_points = 0;                    // the grid's size limit (the reader's default)
  bool relative = false;                  // basin: x and y ranges are offsets from the cycle's
  std::optional<long> max_strides;        // basin
  std::optional<double> tolerance;        // basin, orbit_diagram
  std::optional<long> max_period;         // basin, orbit_diagram
  std::optional<long> transient_strides;  // orbit_diagram
  std::optional<long> recorded_strides;   // orbit_diagram
  bool follow = false;                    // orbit_diagram: each value from the previous one's end
  std::optional<FloquetMethod> floquet;   // sweep; unset: FloquetOptions' default (fd)
  std::optional<long> max_iterations;     // sweep
  std::optional<double> residual_tolerance;  // sweep
  OptionPlaces places;
};

// The field kinds of the grid jobs besides the job layer's (hybridgait/jobs/field_kinds.h):
// A grid axis x (index 0) or y (index 1), an inline table; a basin's names a section state.
// v(const AxisField&, std::vector<GridJob::Axis>& axes) appends it (y's name must differ from x's).
struct AxisField {
  FieldInfo info;
  size_t index = 0;
  bool basin = false;
};
// A limit whose range is checked when it is read, since what it limits is known there (the grid's
// size against max_points, before anything is allocated for it): v(const LimitField&, long&).
struct LimitField {
  FieldInfo info;
  const OptionSpec& spec;
};

namespace field {
// A grid job's number: a study key only (grid jobs are study job kinds).
inline NumberField Grid(const OptionSpec& spec, const std::string& default_text) {
  return Num(spec, default_text, "default " + default_text, "N", kStudyField);
}
inline AxisField GridAxis(const char* key, size_t index, bool basin, const char* required) {
  FieldInfo info = Info(key,
                        basin ? "Basin axis: {state = NAME, from = LO, to = HI, n = N}"
                              : "Grid axis: {param = NAME, from = LO, to = HI, n = N, spacing = "
                                "\"linear\" | \"log\"} or {param = NAME, values = [...]}",
                        "", "TABLE",
                        basin ? "{state = \"dgamma\", from = -0.1, to = 0.1, n = 21}"
                              : "{param = \"slope\", from = 0.01, to = 0.02, n = 11}",
                        kStudyField);
  info.required = required;
  return AxisField{std::move(info), index, basin};
}
inline LimitField GridLimit(long default_points) {
  return LimitField{Info(option::kGridPointLimit.key, option::kGridPointLimit.HelpText(),
                         std::to_string(default_points), "N", option::kGridPointLimit.example,
                         kStudyField),
                    option::kGridPointLimit};
}
}  // namespace field

// A grid job's fields (hybridgait/jobs/job_fields.h) for its kind (sweep, basin, orbit_diagram),
// in the order of the study's known-keys list; the reader sets max_points' default (the kind's)
// before visiting.
template <typename J, typename V>
auto VisitFields(J& job, StudyJobKind kind, V&& v) -> field::IfJob<J, GridJob> {
  // A basin's and an orbit diagram's test for periodic gaits, with the kind's defaults.
  const auto period_test = [&](double tolerance, int max_period) {
    v(field::Grid(option::kScanTolerance, field::Number(tolerance)), job.tolerance, job.places);
    v(field::Grid(option::kMaxPeriod, std::to_string(max_period)), job.max_period, job.places);
  };
  if (kind == StudyJobKind::kSweep) {
    const CycleOptions defaults;
    v(field::GridAxis("x", 0, false,
                      "a sweep job needs x; add e.g. x = {param = \"slope\", from = 0.01, to = "
                      "0.02, n = 11}"),
      job.axes);
    v(field::GridAxis("y", 1, false, nullptr), job.axes);
    v(field::GridLimit(kDefaultGridPoints), job.max_points);
    v(ChoiceField<FloquetMethod>{
          field::Info("floquet", "Floquet multipliers at every point: fd, exact or none",
                      kFloquetMethods.Name(defaults.floquet.method), "METHOD", "fd", kStudyField),
          kFloquetMethods},
      job.floquet);
    v(field::Grid(option::kMaxIterations, std::to_string(defaults.max_iterations)),
      job.max_iterations, job.places);
    v(field::Grid(option::kResidualTolerance, field::Number(defaults.residual_tolerance)),
      job.residual_tolerance, job.places);
  } else if (kind == StudyJobKind::kBasin) {
    const BasinOptions defaults;
    v(field::GridAxis("x", 0, true,
                      "a basin job needs x; add e.g. x = {state = \"dgamma\", from = -0.1, to = "
                      "0.1, n = 21}"),
      job.axes);
    v(field::GridAxis("y", 1, true,
                      "a basin job needs y; add e.g. y = {state = \"dalpha\", from = -0.2, to = "
                      "0.2, n = 21}"),
      job.axes);
    v(FlagField{field::Info("relative", "x and y ranges are offsets from the cycle's values",
                            "false", "", "true", kStudyField)},
      job.relative);
    v(field::Grid(option::kBasinMaxStrides, std::to_string(defaults.max_strides)),
      job.max_strides, job.places);
    period_test(defaults.tolerance, defaults.max_period);
    v(field::GridLimit(kDefaultBasinGridPoints), job.max_points);
  } else if (kind == StudyJobKind::kOrbitDiagram) {
    const OrbitDiagramOptions defaults;
    v(field::GridAxis("x", 0, false,
                      "a orbit_diagram job needs x; add e.g. x = {param = \"slope\", from = "
                      "0.01, to = 0.02, n = 11}"),
      job.axes);
    v(field::Grid(option::kTransientStrides, std::to_string(defaults.transient_strides)),
      job.transient_strides, job.places);
    v(field::Grid(option::kRecordedStrides, std::to_string(defaults.recorded_strides)),
      job.recorded_strides, job.places);
    period_test(defaults.tolerance, defaults.max_period);
    v(FlagField{field::Info("follow",
                            "Each value starts from the previous value's last state (one chain)",
                            "false", "", "true", kStudyField)},
      job.follow);
    v(field::GridLimit(kDefaultGridPoints), job.max_points);
  }
}

// One [[jobs]] table.
struct StudyJob {
  StudyJobKind kind = StudyJobKind::kSimulate;
  std::string name;   // unique within the study; used for the job's file names
  std::string start;  // name of an earlier job whose end state this job starts from; empty: [init]
  std::string where;  // "FILE:LINE: jobs[K]" for messages about this job
  // start names a continue or sweep job: the point the job starts from, by index (0 the first,
  // negative from the end: -1 the last) or as the point whose parameter value is nearest
  // start_near (the first such point on a tie; not for a sweep of two parameters). Exactly one of
  // the two is given then.
  std::optional<long> start_point;
  std::optional<double> start_near;
  // The job's own [jobs.set], [jobs.init] and [jobs.integrator] tables: for this job only, each
  // entry in place of the study's entry of that name (JobSet, JobInit, JobIntegrator).
  std::vector<std::pair<std::string, double>> set;
  std::vector<std::pair<std::string, double>> init;  // not with start (its state is exact)
  StudyIntegrator integrator;
  // The job's options: the job layer's description of its kind (hybridgait/jobs/jobs.h; its model,
  // integrator and output paths are filled from the study when the job is checked), or a grid
  // job's own. Exactly the alternative of `kind`.
  std::variant<SimulateJob, FindCycleJob, ContinueJob, OptimizeJob, GridJob, BifurcationsJob,
               CurveJob, OptimalGaitsJob>
      options;

  template <typename Description>
  const Description& As() const { return std::get<Description>(options); }
  template <typename Description>
  Description& As() { return std::get<Description>(options); }
  // The grid job's description, or nullptr for a simulate, find_cycle, continue or optimize job.
  const GridJob* grid() const { return std::get_if<GridJob>(&options); }
};

// One entry of a study's `plugins`.
struct StudyPlugin {
  std::string path;   // relative to the study file's directory if the file gave a relative one
  std::string where;  // "FILE:LINE: plugins[K]" for messages
};

struct Study {
  std::string file;  // as given to ParseStudy, for messages
  std::vector<StudyPlugin> plugins;  // loaded by the caller before the model is looked up
  std::string name;
  std::string description;
  std::string model;
  std::vector<std::pair<std::string, double>> set;   // [set], in key order
  std::vector<std::pair<std::string, double>> init;  // [init], in key order
  bool raw_init = false;
  StudyIntegrator integrator;
  std::vector<StudyJob> jobs;  // at least one
};

// `base` with every entry of `overrides` in place of base's entry of that name (appended, in
// order, where base has none).
std::vector<std::pair<std::string, double>> MergeValues(
    std::vector<std::pair<std::string, double>> base,
    const std::vector<std::pair<std::string, double>>& overrides);

// What a job runs with: the study's [set] / [init] / [integrator] with the job's own in place.
std::vector<std::pair<std::string, double>> JobSet(const Study& study, const StudyJob& job);
std::vector<std::pair<std::string, double>> JobInit(const Study& study, const StudyJob& job);
StudyIntegrator JobIntegrator(const Study& study, const StudyJob& job);

// Parses and checks the study in `text`; `file_name` names it in messages and gives the default
// name (its base name without ".toml"). The study's plugins are read, not loaded: a caller whose
// study may name a plugin's model loads them first (apps/hybridgait/cmd_study.cc: parse without
// `models`, load, parse again). If `models` is given, the model must be registered there
// and every parameter, state and free/periodic/param name must be one of the model's. Throws
// InvalidArgument (UnknownName for names) with one line naming the file, line, key and fix.
Study ParseStudy(std::string_view text, const std::string& file_name,
                 const ModelRegistry* models = nullptr);

// Reads `path` and parses it as above. Throws InvalidArgument if it cannot be read.
Study ReadStudyFile(const std::string& path, const ModelRegistry* models = nullptr);

}  // namespace hybridgait
