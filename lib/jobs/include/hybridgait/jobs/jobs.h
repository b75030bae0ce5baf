// The numerical jobs of the command line, the study runner and the Python module: simulate,
// find_cycle, continue and optimize, as a library.
//
// Each kind comes in three steps:
//   XJob           the job's description: typed values as given (unset: the library's default),
//                  filled by the command line's flags, a study file's [[jobs]] table or the Python
//                  module's keyword arguments; `places` says where a study file gave each option,
//                  so that a value out of range is named at its line (empty: by its flag);
//   ResolveXJob    checks every value once, against the option schema (core/option_schema.h) and
//                  the model, and resolves the description into what the run needs (the model
//                  inputs, the layer's options). Throws InvalidArgument / UnknownName naming the
//                  option and the fix; nothing is computed. With check_paths, the output paths
//                  are checked too (a study's first check pass leaves them to later, as its
//                  directory may not exist yet);
//   RunXJob        computes and returns the result struct: the layer's result and the resolved
//                  job it came from (model inputs, parameters used), which is all that the writers
//                  need. Nothing is written.
// Writers turn a result into the subcommand's JSON document (XJobToJson, the --json contract in
// the README) and its files (WriteXJobFiles, each written atomically). XJobSucceeded says
// whether the result is a success (the command's exit 0; otherwise a numerical outcome, exit 3).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hybridgait/core/option_schema.h"
#include "hybridgait/continuation/continuation.h"
#include "hybridgait/continuation/limit_cycle_problem.h"
#include "hybridgait/core/declare_name_table.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/jobs/branch_fields.h"
#include "hybridgait/jobs/field_kinds.h"
#include "hybridgait/jobs/model_inputs.h"
#include "hybridgait/jobs/stride_map_job.h"
#include "hybridgait/optimize/optimize.h"
#include "hybridgait/pictures/branch_plot.h"
#include "hybridgait/results/branch_output.h"
#include "hybridgait/scan/parallel.h"  // option::kThreads
#include "hybridgait/sim/simulator.h"
#include "hybridgait/text/json.h"

namespace hybridgait {

namespace option {
// The user-given options of this layer: simulate's stride count (OptionSpec:
// hybridgait/core/option_schema.h; the command line, the study reader and IsValid check them).
inline constexpr OptionSpec kSimulateStrides{"strides", OptionType::kInteger, 1, 1e6, false, "5",
                                             "a number of strides", "Strides to simulate"};
}  // namespace option

// ------------------------------------------------------------------------------------ simulate

// The sample interval when `out` is given without output_interval [model time].
constexpr double kSimulateDefaultOutputInterval = 0.01;
// Most CSV rows `out` may need (about 150 MB of text), bounded before the simulation starts from
// strides x t_max / output_interval (t_max bounds every stride's duration).
constexpr double kSimulateMaxOutputRows = 1e6;
// Without max_events, the event budget grows with the strides asked for, so that every allowed
// stride count can succeed for a walker with a few events per stride.
constexpr int kSimulateEventsPerStride = 10;

struct SimulateJob {
  ModelInputOptions model;
  IntegratorFlags integrator;
  std::optional<long> strides;  // unset: 1
  std::optional<long> max_events;
  std::string out;  // samples CSV; empty: none
  std::optional<double> output_interval;
  OptionPlaces places;
};

// Its fields (hybridgait/jobs/job_fields.h).
template <typename J, typename V>
auto VisitFields(J& job, V&& v) -> field::IfJob<J, SimulateJob> {
  v(GroupField{"model"}, job.model);
  v(field::Num(option::kSimulateStrides, "1", "N"), job.strides, job.places);
  v(GroupField{"integrator"}, job.integrator);
  v(field::Num(option::kMaxEvents, "",
               "default " + std::to_string(SimulatorOptions{}.max_events) + " or " +
                   std::to_string(kSimulateEventsPerStride) + " per stride, whichever is more",
               "N"),
    job.max_events, job.places);
  v(TextField{field::Info("out", "Write time samples as CSV (t, states, discrete states)", "",
                          "FILE.csv", "samples.csv", kCliAndPython)},
    job.out);
  NumberField interval = field::Num(option::kOutputInterval,
                                    field::Number(kSimulateDefaultOutputInterval),
                                    "default " + field::Number(kSimulateDefaultOutputInterval) +
                                        "; at most " + field::Number(kSimulateMaxOutputRows) +
                                        " rows in all",
                                    "DT");
  interval.info.cli_needs = "out";
  v(interval, job.output_interval, job.places);
}

// The simulator options and the stride count that `job` asks for, every value checked (and, with
// check_paths, `out` writable); throws InvalidArgument naming the flag and the fix.
SimulatorOptions ResolveSimulateOptions(const SimulateJob& job, bool check_paths, int* strides);

struct ResolvedSimulateJob {
  ModelInputs in;
  SimulatorOptions options;
  int strides = 1;
  std::string out;
};
ResolvedSimulateJob ResolveSimulateJob(const SimulateJob& job, const ModelRegistry& models,
                                       bool check_paths = true);

struct SimulateJobResult {
  ResolvedSimulateJob job;
  SimulationResult simulation;
};
SimulateJobResult RunSimulateJob(ResolvedSimulateJob job);
bool SimulateJobSucceeded(const SimulateJobResult& r);

// What happened to the samples CSV (job.out): written, or why not (a stopped simulation still
// writes its samples; non-finite samples are never written).
struct SamplesReport {
  bool written = false;
  int rows = 0;
  std::string note;
};
// Writes the samples CSV if the job has one (an empty report otherwise).
SamplesReport WriteSimulateJobFiles(const SimulateJobResult& r);
// The simulate JSON; with an `out` path, its "out" entry from `samples`.
Json SimulateJobToJson(const SimulateJobResult& r, const SamplesReport& samples);

// ---------------------------------------------------------------------------------- find_cycle

// The multipliers a find_cycle or optimize job asks for: FloquetMethod's two, or none at all.
enum class FloquetChoice { kFiniteDifference, kExact, kNone };
inline constexpr NamedValue<FloquetChoice> kFloquetChoiceNames[] = {
    {FloquetChoice::kFiniteDifference, "fd"},
    {FloquetChoice::kExact, "exact"},
    {FloquetChoice::kNone, "none"},
};
HYBRIDGAIT_NAME_TABLE(FloquetChoice, kFloquetChoices, "Floquet method", kFloquetChoiceNames);
// `options` with the choice applied: compute_floquet off for kNone, else the method.
void ApplyFloquetChoice(FloquetChoice choice, CycleOptions* options);

struct FindCycleJob {
  ModelInputOptions model;
  IntegratorFlags integrator;
  std::vector<std::string> free;      // empty: the model's section().free
  std::vector<std::string> periodic;  // empty: the model's section().periodic
  std::optional<FloquetChoice> floquet;  // unset: CycleOptions' default (fd)
  bool fixed_period = false;          // the classical multiplier 1 along the flow
  std::optional<long> strides;
  std::optional<Shooting> shooting;   // unset: CycleOptions' default (single)
  std::optional<long> segments;       // multiple shooting; default one per stride
  std::optional<long> max_iterations;
  std::optional<double> residual_tolerance;
  OptionPlaces places;
};

// Its fields (hybridgait/jobs/job_fields.h).
template <typename J, typename V>
auto VisitFields(J& job, V&& v) -> field::IfJob<J, FindCycleJob> {
  const CycleOptions defaults;
  v(GroupField{"model"}, job.model);
  v(field::FreeStates(), job.free);
  v(field::PeriodicStates(), job.periodic);
  v(ChoiceField<FloquetChoice>{
        field::Info("floquet",
                    "Floquet multipliers by central differences (fd, default), exactly from "
                    "sensitivities and saltation matrices (exact), or not at all (none)",
                    "fd", "METHOD", "fd"),
        kFloquetChoices},
    job.floquet);
  v(field::FixedPeriod(), job.fixed_period);
  v(field::StridesPerMap(), job.strides, job.places);
  v(field::ShootingChoice(), job.shooting);
  v(field::Segments(), job.segments, job.places);
  v(field::Num(option::kMaxIterations, std::to_string(defaults.max_iterations), "N"),
    job.max_iterations, job.places);
  v(field::Num(option::kResidualTolerance, field::Number(defaults.residual_tolerance), "X"),
    job.residual_tolerance, job.places);
  v(GroupField{"integrator"}, job.integrator);
}

struct ResolvedFindCycleJob {
  ModelInputs in;
  CycleOptions options;
};
ResolvedFindCycleJob ResolveFindCycleJob(const FindCycleJob& job, const ModelRegistry& models);

struct FindCycleJobResult {
  ResolvedFindCycleJob job;
  CycleResult cycle;
};
FindCycleJobResult RunFindCycleJob(ResolvedFindCycleJob job);
// Converged, and the multipliers computed if they were asked for.
bool FindCycleJobSucceeded(const FindCycleJobResult& r);
Json FindCycleJobToJson(const FindCycleJobResult& r);

// ------------------------------------------------------------------------------------ continue

// Largest arclength step by default: about 10 points across the simplest walker's stable range,
// so that the plot shows the branch's shape. Arclength is measured in (free state, parameter).
constexpr double kContinueDefaultMaxStep = 0.02;

struct ContinueJob {
  ModelInputOptions model;
  IntegratorFlags integrator;
  std::string param;
  std::optional<double> to;
  std::optional<double> from;
  std::optional<double> step;
  std::optional<double> max_step;
  std::optional<long> max_points;
  std::string out;   // branch CSV; empty: none
  std::string plot;  // branch SVG; empty: none
  std::string plot_y;
  std::string save;  // continue JSON; empty: none
  std::string resume;  // a saved continue JSON to go on from
  std::optional<long> strides;        // strides per map (default 1)
  std::optional<Shooting> shooting;   // unset: single
  std::optional<long> segments;       // multiple shooting; default one per stride
  OptionPlaces places;
};

// Its fields (hybridgait/jobs/job_fields.h).
namespace field {
inline constexpr const char* kContinueNeedsParam =
    "a continue job needs param; add e.g. param = \"slope\"";
inline constexpr const char* kContinueNeedsTo =
    "a continue job needs to; add the end value, e.g. to = 0.02";
}  // namespace field

// The first branch's texts of a continue job (and of a bifurcations job's first branch).
inline field::BranchTexts ContinueBranchTexts() {
  const ContinuationOptions defaults;
  field::BranchTexts t;
  t.param_help = "Continued parameter (e.g. slope)";
  t.param_example = "slope";
  t.param_required = field::kContinueNeedsParam;
  t.to_required = field::kContinueNeedsTo;
  t.step_default = field::Number(defaults.initial_step);
  t.max_step_default = field::Number(kContinueDefaultMaxStep);
  t.max_points_default = std::to_string(defaults.max_points);
  return t;
}

template <typename J, typename V>
auto VisitFields(J& job, V&& v) -> field::IfJob<J, ContinueJob> {
  v(GroupField{"model"}, job.model);
  field::VisitBranchFields(v, ContinueBranchTexts(), job.param, job.to, job.step, job.max_step,
                           job.max_points, job.places, [&] {
                             v(field::Num(option::kFrom, "",
                                          "default: the parameter's default or --set value; the "
                                          "cycle there is reached by continuation from it",
                                          "VALUE"),
                               job.from, job.places);
                           });
  v(field::StridesPerMap(), job.strides, job.places);
  v(field::ShootingChoice(), job.shooting);
  v(field::Segments(), job.segments, job.places);
  v(GroupField{"integrator"}, job.integrator);
  v(TextField{field::Info("out", "Write the branch as CSV, one row per point", "", "FILE.csv",
                          "branch.csv", kCliAndPython)},
    job.out);
  v(TextField{field::Info("plot", "Write an SVG plot of the branch and its multipliers", "",
                          "FILE.svg", "branch.svg", kCliAndPython)},
    job.plot);
  v(TextField{field::Info("plot_y",
                          "Quantity on the plot's vertical axis: a stride output (stride_time, "
                          "the default; speed, ...) or a state",
                          "stride_time", "NAME", "stride_time"),
              true},
    job.plot_y);
  v(TextField{field::Info("save", "Write the continue JSON (the --resume format) to a file", "",
                          "FILE.json", "branch.json", kCliAndPython)},
    job.save);
  v(TextField{field::Info("resume",
                          "Go on from the last two points of a branch saved by --save or --json",
                          "", "FILE.json", "branch.json", kCliAndPython)},
    job.resume);
}

struct ResolvedContinueJob {
  ModelInputs in;
  std::string param;
  double base = 0;  // the parameter's own value (default or set), where the start cycle is found
  double from = 0;  // where the branch starts
  bool resuming = false;
  BranchDocument saved;  // resuming: the saved branch
  ContinuationOptions continuation;
  BranchPlotOptions plot;
  std::string out, plot_path, save;
  std::optional<double> from_given;  // the job's `from` (unset: base)
  OptionPlaces places;
  LimitCycleProblemOptions problem_options;
  std::unique_ptr<LimitCycleProblem> problem;  // on in.model
};
ResolvedContinueJob ResolveContinueJob(const ContinueJob& job, const ModelRegistry& models,
                                       bool check_paths = true);
// The parts of a resolved continue job that depend on its model inputs (base, from, the problem)
// for other inputs `in` (of the same model), the options kept as resolved: ResolveContinueJob's
// last step, and a study job's completion with its start, known only when it runs. Throws
// InvalidArgument as ResolveContinueJob (e.g. from equal to to, when from is the new base).
void SetContinueInputs(ResolvedContinueJob* job, ModelInputs in);

struct ContinueJobResult {
  ResolvedContinueJob job;
  ContinuationResult continuation;
  BranchDocument document;  // the branch with its provenance (the continue JSON)
};
// The start of a job that does not resume: the cycle at the parameter's own value (found as
// find-cycle finds it), continued to `from` if that differs. True with *x0 and *lambda0; false
// with *failure (status no_start_point, the reason, and the counters of a failed approach).
bool FindContinueStart(ResolvedContinueJob& job, Eigen::VectorXd* x0, double* lambda0,
                       ContinuationResult* failure);
// `progress` (optional) is called after every point, as Continue's callback.
ContinueJobResult RunContinueJob(ResolvedContinueJob job, const ContinuationCallback& progress = {});
bool ContinueJobSucceeded(const ContinueJobResult& r);
// The branch plot (SVG) the job's --plot gets; empty if it names none or the branch has no points.
std::string ContinueJobPlot(const ContinueJobResult& r);
// Writes the CSV, SVG and saved JSON the job names (the CSV and SVG only if the branch has
// points), all or nothing.
void WriteContinueJobFiles(const ContinueJobResult& r);
Json ContinueJobToJson(const ContinueJobResult& r);

// ------------------------------------------------------------------------------------ optimize

struct OptimizeJob {
  ModelInputOptions model;
  IntegratorFlags integrator;
  std::optional<std::string> objective;  // unset: OptimizeOptions' default (COT)
  std::vector<std::string> vary;
  std::vector<ParameterBounds> bounds;
  std::optional<OptimizeAlgorithm> algorithm;  // unset: OptimizeOptions' default (bobyqa)
  std::optional<long> max_evals;
  std::optional<FloquetChoice> floquet;  // unset: CycleOptions' default (fd)
  std::optional<PeriodicityFormulation> periodicity;  // unset: the algorithm's default
  bool check_gradients = false;  // compare the gradients with central differences, no optimization
  std::optional<long> starts, seed, threads;  // option::kStarts, kSeed, kThreads
  std::optional<double> max_multiplier;  // bound on every Floquet multiplier's modulus (cobyla)
  std::optional<double> min_event_rate;  // transversality bound on every event crossing
  std::optional<double> initial_step;    // option::kInitialStep
  std::optional<long> strides;           // strides per map (default 1)
  std::optional<Shooting> shooting;      // the inner cycle search's (unset: single)
  std::optional<long> segments;          // multiple shooting; default one per stride
  OptionPlaces places;
};

// Its fields (hybridgait/jobs/job_fields.h).
template <typename J, typename V>
auto VisitFields(J& job, V&& v) -> field::IfJob<J, OptimizeJob> {
  const OptimizeOptions defaults;
  v(GroupField{"model"}, job.model);
  v(TextField{field::Info("objective",
                          "Stride output to minimize (default " + defaults.objective +
                              "; see 'hybridgait models MODEL'), or max_abs_multiplier (the "
                              "largest Floquet multiplier modulus; derivative-free algorithms)",
                          defaults.objective, "NAME", "COT"),
              true},
    job.objective);
  FieldInfo vary = field::Required(
      field::Info("vary", "Parameters to vary, comma-separated", "", "NAMES", "sinalphaF_1"),
      "an optimize job needs vary; add e.g. vary = [\"sinalphaF_1\"]");
  vary.cli_required = true;
  v(NamesField{std::move(vary), "parameter", "sinalphaF_1,cosalphaF_1", "\"sinalphaF_1\""},
    job.vary);
  v(BoundsField{field::Info("bounds",
                            "Bounds of a varied parameter, NAME=LO:HI (repeatable; default: its "
                            "range within value +- max(|value|, 0.1))",
                            "", "NAME=LO:HI", "sinalphaF_1=-0.2:0.4")},
    job.bounds);
  v(ChoiceField<OptimizeAlgorithm>{
        field::Info("algorithm",
                    "bobyqa (default), cobyla, neldermead, sbplx: derivative-free, inner "
                    "periodic solve; mma, ccsaq, lbfgs, bfgs: exact gradients along the cycles "
                    "(inner; bfgs halves a step that finds no gait); "
                    "slsqp, auglag: exact gradients, periodicity as equality constraints",
                    kOptimizeAlgorithms.Name(defaults.algorithm), "NAME", "bobyqa"),
        kOptimizeAlgorithms},
    job.algorithm);
  v(ChoiceField<PeriodicityFormulation>{
        field::Info("periodicity",
                    "inner (the cycle found at every evaluation) or constraints (slsqp, auglag); "
                    "default: constraints for slsqp and auglag, else inner",
                    "", "inner|constraints", "inner"),
        kPeriodicityFormulations},
    job.periodicity);
  v(field::StridesPerMap(), job.strides, job.places);
  v(field::ShootingChoice(), job.shooting);
  v(field::Segments(), job.segments, job.places);
  v(field::Num(option::kStarts, "1", "N"), job.starts, job.places);
  v(field::Num(option::kSeed, "1", "N"), job.seed, job.places);
  v(field::Num(option::kThreads, "", "of the starts; default: all cores", "N", kCliAndPython),
    job.threads, job.places);
  v(field::Num(option::kMaxMultiplier, "",
               "through the smooth bound ||M^64||_F^(1/64) of the exact monodromy matrix", "R"),
    job.max_multiplier, job.places);
  v(field::Num(option::kMinEventRate, "",
               "|dg/dt| / (|dg/dy| |f| + |dg/dt|) at the crossing; 0 is grazing", "EPS"),
    job.min_event_rate, job.places);
  v(field::Num(option::kInitialStep, field::Number(defaults.initial_step), "X"), job.initial_step,
    job.places);
  v(FlagField{field::Info("check_gradients",
                          "Only compare the exact gradients with central differences at the "
                          "start and report the worst entry (gradient algorithms)",
                          "false", "", "true")},
    job.check_gradients);
  v(field::Num(option::kMaxEvals, std::to_string(defaults.max_evaluations), "N"), job.max_evals,
    job.places);
  v(ChoiceField<FloquetChoice>{
        field::Info("floquet", "Floquet multipliers of the final gait: fd (default), exact or none",
                    "fd", "METHOD", "fd"),
        kFloquetChoices},
    job.floquet);
  v(GroupField{"integrator"}, job.integrator);
}

struct ResolvedOptimizeJob {
  ModelInputs in;
  OptimizeOptions options;
};
ResolvedOptimizeJob ResolveOptimizeJob(const OptimizeJob& job, const ModelRegistry& models);

struct OptimizeJobResult {
  ResolvedOptimizeJob job;
  OptimizeResult optimize;
};
// `progress` (optional) is called after every evaluation, as Optimize's callback.
OptimizeJobResult RunOptimizeJob(ResolvedOptimizeJob job, const OptimizeCallback& progress = {});
bool OptimizeJobSucceeded(const OptimizeJobResult& r);
Json OptimizeJobToJson(const OptimizeJobResult& r);

}  // namespace hybridgait
