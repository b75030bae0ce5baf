// The numerical jobs (hybridgait/jobs/jobs.h): each value checked once as the job is resolved,
// then the run, then the writers.
#include "hybridgait/jobs/jobs.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/log.h"
#include "hybridgait/results/cycle_json.h"
#include "hybridgait/results/optimize_json.h"
#include "hybridgait/results/simulation_json.h"
#include "hybridgait/scan/parallel.h"  // option::kThreads
#include "hybridgait/text/atomic_file.h"
#include "hybridgait/text/csv.h"

namespace hybridgait {
namespace {

// As the command line's tables print numbers (%.10g; never a NaN as if it were a number).
std::string Number10(double x) { return std::isfinite(x) ? NumberForMessage(x, 10) : "non-finite"; }

}  // namespace

// ------------------------------------------------------------------------------------ simulate

SimulatorOptions ResolveSimulateOptions(const SimulateJob& job, bool check_paths, int* strides_out) {
  const int strides =
      static_cast<int>(OptionValue(option::kSimulateStrides, job.strides, 1, job.places));
  *strides_out = strides;
  SimulatorOptions options = ResolveIntegratorFlags(job.integrator, SimulatorOptions{});
  if (job.max_events) {
    options.max_events =
        static_cast<int>(OptionValue(option::kMaxEvents, job.max_events, 0, job.places));
  } else {
    options.max_events = std::max(options.max_events, kSimulateEventsPerStride * strides);
  }
  if (!job.out.empty()) {
    if (check_paths) CheckWritablePath(job.out);
    options.output_interval = kSimulateDefaultOutputInterval;
  }
  if (job.output_interval) {
    options.output_interval =
        OptionValue(option::kOutputInterval, job.output_interval, 0, job.places);
  }
  if (options.output_interval > 0) {
    const double rows = strides * options.t_max / options.output_interval;
    Require(rows <= kSimulateMaxOutputRows,
            "--out would need up to " + NumberForMessage(rows) + " rows (--strides " +
                std::to_string(strides) + " x --t-max " + NumberForMessage(options.t_max) +
                " / --output-interval " + NumberForMessage(options.output_interval) +
                "), more than the limit of " + NumberForMessage(kSimulateMaxOutputRows) +
                "; give a larger --output-interval, fewer --strides or a smaller --t-max");
  }
  std::string why;
  Require(options.IsValid(&why), "invalid simulator options: " + why);
  return options;
}

ResolvedSimulateJob ResolveSimulateJob(const SimulateJob& job, const ModelRegistry& models,
                                       bool check_paths) {
  ResolvedSimulateJob r;
  r.in = ResolveModelInputs(job.model, models);
  r.options = ResolveSimulateOptions(job, check_paths, &r.strides);
  r.out = job.out;
  return r;
}

SimulateJobResult RunSimulateJob(ResolvedSimulateJob job) {
  const HybridModel& m = *job.in.model;
  Logger().debug("simulate {}: {} stride(s), rtol {}, atol {}, t_max {}", m.name(), job.strides,
                 job.options.rtol, job.options.atol, job.options.t_max);
  Simulator simulator(m, job.options);
  SimulationResult r = simulator.Simulate(job.in.y0, job.in.z0, job.in.p, job.strides);
  Logger().debug("simulate {}: {} after {} events ({} steps)", m.name(), ToString(r.status),
                 r.events.size(), r.counters.steps);
  return {std::move(job), std::move(r)};
}

bool SimulateJobSucceeded(const SimulateJobResult& r) { return r.simulation.ok(); }

SamplesReport WriteSimulateJobFiles(const SimulateJobResult& r) {
  SamplesReport report;
  const std::string& path = r.job.out;
  if (path.empty()) return report;
  if (r.simulation.samples.size() == 0) {
    report.note = "no samples were recorded, so " + path + " was not written";
    return report;
  }
  const Eigen::MatrixXd rows = SampleMatrix(r.simulation.samples);
  if (!rows.allFinite()) {
    // Never write a NaN as if it were a result; the status says what went wrong.
    report.note = "the samples contain non-finite values, so " + path + " was not written";
    return report;
  }
  WriteCsvFile(path, SampleColumns(*r.job.in.model), rows);
  report.written = true;
  report.rows = static_cast<int>(rows.rows());
  return report;
}

Json SimulateJobToJson(const SimulateJobResult& r, const SamplesReport& samples) {
  const ModelInputs& in = r.job.in;
  Json doc = SimulationToJson(*in.model, in.p, in.y0, in.z0, r.job.strides, r.simulation);
  if (!r.job.out.empty()) {
    doc["out"] = {{"path", r.job.out},
                  {"written", samples.written},
                  {"rows", samples.rows},
                  {"note", samples.note}};
  }
  return doc;
}

// ---------------------------------------------------------------------------------- find_cycle

void ApplyFloquetChoice(FloquetChoice choice, CycleOptions* options) {
  switch (choice) {
    case FloquetChoice::kFiniteDifference:
      options->floquet.method = FloquetMethod::kFiniteDifference;
      return;
    case FloquetChoice::kExact:
      options->floquet.method = FloquetMethod::kExact;
      return;
    case FloquetChoice::kNone:
      options->compute_floquet = false;
      return;
  }
}

namespace {
// A job's shooting and segments (find-cycle, continue, optimize) into *shooting and *segments
// (kept where the job leaves them unset); --segments only with --shooting multiple.
void ResolveShooting(const std::optional<Shooting>& shooting_given,
                     const std::optional<long>& segments_given, const OptionPlaces& places,
                     Shooting* shooting, int* segments) {
  if (shooting_given) *shooting = *shooting_given;
  if (segments_given) {
    *segments = static_cast<int>(OptionValue(option::kSegments, segments_given, 0, places));
    Require(*shooting == Shooting::kMultiple,
            "--segments needs --shooting multiple (single shooting has one segment)");
  }
}
}  // namespace

ResolvedFindCycleJob ResolveFindCycleJob(const FindCycleJob& job, const ModelRegistry& models) {
  ResolvedFindCycleJob r;
  r.in = ResolveModelInputs(job.model, models);
  CycleOptions& options = r.options;
  options.stride_map.simulator = ResolveIntegratorFlags(job.integrator, SimulatorOptions{});
  if (!job.free.empty()) options.stride_map.free_states = job.free;
  if (!job.periodic.empty()) options.stride_map.periodic_states = job.periodic;
  if (job.strides) {
    options.stride_map.strides =
        static_cast<int>(OptionValue(option::kCycleStrides, job.strides, 1, job.places));
  }
  options.max_iterations = static_cast<int>(
      OptionValue(option::kMaxIterations, job.max_iterations, options.max_iterations, job.places));
  options.residual_tolerance = OptionValue(option::kResidualTolerance, job.residual_tolerance,
                                           options.residual_tolerance, job.places);
  ResolveShooting(job.shooting, job.segments, job.places, &options.shooting, &options.segments);
  if (job.floquet) ApplyFloquetChoice(*job.floquet, &options);
  if (options.compute_floquet && job.fixed_period) {
    options.floquet.flow_multiplier = FlowMultiplier::kFixedPeriod;
  }
  std::string why;
  // IsValid first: the message's argument may be evaluated before the condition's.
  const bool valid = options.IsValid(&why);
  Require(valid, "invalid find-cycle options: " + why);
  // The finder checks the free and periodic names and what multiple shooting needs (FindCycle
  // would, later).
  const CycleFinder check(*r.in.model, options);
  return r;
}

FindCycleJobResult RunFindCycleJob(ResolvedFindCycleJob job) {
  const ModelInputs& in = job.in;
  Logger().debug("find-cycle {}: unknowns from the guess, floquet {}", in.model->name(),
                 job.options.compute_floquet ? ToString(job.options.floquet.method) : "none");
  CycleResult c = FindCycle(*in.model, in.y0, in.z0, in.p, job.options);
  return {std::move(job), std::move(c)};
}

bool FindCycleJobSucceeded(const FindCycleJobResult& r) {
  if (!r.cycle.converged()) return false;
  return !(r.cycle.floquet_computed && !r.cycle.floquet.ok());
}

Json FindCycleJobToJson(const FindCycleJobResult& r) { return CycleToJson(*r.job.in.model, r.cycle); }

// ------------------------------------------------------------------------------------ continue

namespace {

// A resumed branch goes on along the secant of its last two points: a target behind its end would
// be walked away from for max_points points. Refused, with the two ways to get there.
void RequireTargetAhead(const Branch& saved, double target, const std::string& path) {
  if (saved.points.size() < 2) return;  // Resume names that problem
  const double first = saved.points.front().parameter;
  const double last = saved.points.back().parameter;
  const double prev = saved.points[saved.points.size() - 2].parameter;
  if ((target - last) * (last - prev) >= 0) return;
  const bool up = last > prev;
  throw InvalidArgument("--to " + Number10(target) + " lies behind the end of the branch in " +
                        path + ", which goes on towards " + (up ? "larger" : "smaller") + " " +
                        saved.parameter + " from " + Number10(last) + "; give a --to " +
                        (up ? "above " : "below ") + Number10(last) +
                        ", or start a new branch with --from " + Number10(first) + " --to " +
                        Number10(target) + " without --resume");
}

}  // namespace

ResolvedContinueJob ResolveContinueJob(const ContinueJob& o, const ModelRegistry& models,
                                       bool check_paths) {
  Require(!o.param.empty(), "--param is required; name the continued parameter, e.g. --param slope");
  Require(o.to.has_value(), "--to is required; give the parameter value where the branch ends");
  ResolvedContinueJob r;
  r.resuming = !o.resume.empty();
  Require(!(r.resuming && o.from),
          "--from cannot be combined with --resume: the branch goes on from its last two points");
  Require(!(r.resuming && !o.model.set.empty()),
          "--set cannot be combined with --resume: the saved branch fixes the parameters");
  ModelInputs in = ResolveModelInputs(o.model, models);
  const HybridModel& m = *in.model;
  m.parameters().IndexOf(o.param, "model " + m.name());
  r.param = o.param;
  r.places = o.places;

  if (r.resuming) {
    // Only a regular file: a device such as /dev/zero would be read forever.
    std::error_code ec;
    const auto st = std::filesystem::status(o.resume, ec);
    Require(std::filesystem::is_regular_file(st),
            "cannot read --resume '" + o.resume + "': " +
                (std::filesystem::exists(st) ? "it is not a regular file" : "it does not exist") +
                "; give the JSON file written by --save or --json");
    try {
      r.saved = ReadBranchJson(o.resume);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(std::string("--resume: ") + e.what() +
                            "; give the JSON file written by --save or --json");
    }
    Require(r.saved.model == m.name(), "--resume " + o.resume + " holds a branch of model '" +
                                           r.saved.model + "', not " + m.name() +
                                           "; give the same MODEL as when it was saved");
    Require(r.saved.branch.parameter == o.param,
            "--resume " + o.resume + " continues '" + r.saved.branch.parameter + "', not '" +
                o.param + "'; give --param " + r.saved.branch.parameter);
    for (const auto& [name, value] : r.saved.parameters) {
      in.p(m.parameters().IndexOf(name, "model " + m.name() + " (in " + o.resume + ")")) = value;
    }
    m.CheckParameters(in.p.data());
  }

  ContinuationOptions& copt = r.continuation;
  copt.target = OptionValue(option::kTo, o.to, 0, o.places);
  copt.max_step = kContinueDefaultMaxStep;
  if (o.max_step) {
    copt.max_step = OptionValue(option::kMaxStep, o.max_step, kContinueDefaultMaxStep, o.places);
    copt.initial_step = std::min(copt.initial_step, copt.max_step);
    copt.min_step = std::min(copt.min_step, copt.max_step);
  }
  r.from_given = o.from;
  if (o.from) OptionValue(option::kFrom, o.from, 0, o.places);
  // Both ends inside the parameter's declared range: a branch towards a value the model does not
  // accept would run until it fails.
  const Variable& pv = m.parameters()[m.parameters().IndexOf(o.param)];
  for (const auto& [flag, value] : {std::pair{"--to", o.to}, std::pair{"--from", o.from}}) {
    Require(!value || pv.InBounds(*value),
            [&, flag = flag, value = value] {
              return std::string(flag) + " " + Number10(*value) + " is outside the range " +
                     pv.RangeText() + " of parameter '" + o.param + "' of model " + m.name() +
                     "; give a value inside it";
            });
  }
  if (r.resuming) RequireTargetAhead(r.saved.branch, copt.target, o.resume);
  if (o.step) {
    const double h = OptionValue(option::kStep, o.step, 0, o.places);
    copt.initial_step = h;
    copt.max_step = std::max(copt.max_step, h);
    copt.min_step = std::min(copt.min_step, h);
  }
  copt.max_points =
      static_cast<int>(OptionValue(option::kMaxPoints, o.max_points, copt.max_points, o.places));
  LimitCycleProblemOptions& lopt = r.problem_options;
  lopt.parameter = o.param;
  lopt.stride_map.simulator = ResolveIntegratorFlags(o.integrator, SimulatorOptions{});
  lopt.stride_map.strides = static_cast<int>(
      OptionValue(option::kCycleStrides, o.strides, lopt.stride_map.strides, o.places));
  ResolveShooting(o.shooting, o.segments, o.places, &lopt.shooting, &lopt.segments);
  {
    std::string bad;
    const bool shooting_valid = lopt.IsValid(&bad);  // before the message reads `bad`
    Require(shooting_valid, [&] { return "invalid continue options: " + bad; });
  }
  // The stride map is accurate to about rtol, so F = P(x) - x is resolved to 10 rtol.
  copt.residual_tolerance = 10 * lopt.stride_map.simulator.rtol;
  copt.fd_step = 1e-6;
  std::string why;
  Require(copt.IsValid(&why), why);
  // From and to given and the same: found before the model's inputs matter.
  Require(r.resuming || !o.from || *o.from != copt.target,
          "--from and --to are both " + Number10(*o.from) + "; give a different --to");
  // Outputs: each a writable path, no two the same.
  if (check_paths) CheckOutputPaths({{"--out", o.out}, {"--plot", o.plot}, {"--save", o.save}});
  r.out = o.out;
  r.plot_path = o.plot;
  r.save = o.save;
  if (!o.plot_y.empty() && !m.HasOutput(o.plot_y) && !m.continuous_states().Find(o.plot_y)) {
    std::vector<std::string> known;
    for (const OutputSpec& out : m.outputs()) known.push_back(out.name);
    for (int i = 0; i < m.ny(); ++i) known.push_back(m.continuous_states()[i].name);
    throw UnknownName("unknown plot quantity '" + o.plot_y + "' for --plot-y of model " +
                      m.name() + "; known: " + JoinNames(known));
  }
  r.plot.y = o.plot_y;
  r.plot.title = m.name() + ": " + (o.plot_y.empty() ? std::string("stride_time") : o.plot_y) +
                 " vs " + o.param;
  // Units on the plot's axes, from the model's layouts (stride_time and speed have none there).
  if (const auto k = m.parameters().Find(o.param)) r.plot.x_unit = m.parameters()[*k].unit;
  if (const auto k = m.continuous_states().Find(o.plot_y)) r.plot.y_unit = m.continuous_states()[*k].unit;

  SetContinueInputs(&r, std::move(in));
  return r;
}

void SetContinueInputs(ResolvedContinueJob* r, ModelInputs in) {
  r->problem.reset();  // it refers to the model it replaces
  r->in = std::move(in);
  const HybridModel& m = *r->in.model;
  r->base = r->in.p(m.parameters().IndexOf(r->param, "model " + m.name()));
  r->from = r->from_given ? *r->from_given : r->base;
  Require(r->resuming || r->from != r->continuation.target,
          "--from and --to are both " + Number10(r->from) + "; give a different --to");
  r->problem = std::make_unique<LimitCycleProblem>(m, r->problem_options, r->in.p, r->in.y0, r->in.z0);
}

bool FindContinueStart(ResolvedContinueJob& job, Eigen::VectorXd* x0, double* lambda0,
                       ContinuationResult* failure) {
  const ModelInputs& in = job.in;
  const HybridModel& m = *in.model;
  LimitCycleProblem& problem = *job.problem;
  const ContinuationOptions& copt = job.continuation;
  const std::string& param = job.param;
  // The cycle at the parameter's own value, from the default (or --init) state, found as
  // `hybridgait find-cycle` finds it.
  CycleOptions find;
  find.residual_tolerance = copt.residual_tolerance;
  find.compute_floquet = false;
  const CycleResult cycle = problem.FindCycle(in.y0, job.base, find);
  *x0 = problem.CycleUnknowns(cycle, in.y0);
  *lambda0 = job.base;
  if (!cycle.converged()) {
    *failure = ContinuationResult{};
    failure->status = ContinuationStatus::kNoStartPoint;
    failure->message = "no cycle at " + param + " = " + Number10(job.base) + " from the " +
                       (in.initialized.empty() ? "model's default" : "given") + " state: " +
                       ToString(cycle.status) + " (" + cycle.message + ")";
    failure->branch.parameter = param;
    return false;
  }
  if (job.from == job.base) return true;
  // The default (or given) state is a guess for the cycle at the parameter's own value: the
  // start at `from` is reached by continuing there first, along the same family of gaits.
  ContinuationOptions reach = copt;
  reach.target = job.from;
  reach.initial_direction = 0;
  reach.detect_bifurcations = false;
  const ContinuationResult pre = Continue(problem, *x0, job.base, reach);
  Logger().debug("continue {}: reaching the start {} = {}: {}", m.name(), param, job.from,
                 pre.message);
  if (pre.status != ContinuationStatus::kReachedEnd) {
    *failure = pre;
    failure->status = ContinuationStatus::kNoStartPoint;
    failure->message = "no cycle at the start " + param + " = " + Number10(job.from) +
                       ": continuing from the model's gait at " + param + " = " +
                       Number10(job.base) + " failed (" + pre.message + ")";
    failure->branch.points.clear();
    failure->branch.bifurcations.clear();
    return false;
  }
  *x0 = pre.branch.points.back().x;
  *lambda0 = job.from;
  return true;
}

ContinueJobResult RunContinueJob(ResolvedContinueJob job, const ContinuationCallback& callback) {
  const HybridModel& m = *job.in.model;
  LimitCycleProblem& problem = *job.problem;
  const std::string& param = job.param;
  const ContinuationCallback progress = [&](const Branch& b) {
    Logger().debug("continue {}: point {} at {} = {}", m.name(), b.points.size() - 1, param,
                   b.points.back().parameter);
    return callback ? callback(b) : true;
  };
  ContinuationResult r;
  if (job.resuming) {
    r = Resume(problem, job.saved.branch, job.continuation, progress);
  } else {
    Eigen::VectorXd x0;
    double lambda0 = 0;
    if (FindContinueStart(job, &x0, &lambda0, &r)) {
      r = Continue(problem, x0, lambda0, job.continuation, progress);
    }
  }
  BranchDocument doc =
      MakeBranchDocument(r, m.name(), NamedParameters(m, problem.Parameters(job.base)));
  return {std::move(job), std::move(r), std::move(doc)};
}

bool ContinueJobSucceeded(const ContinueJobResult& r) {
  return r.continuation.status == ContinuationStatus::kReachedEnd;
}

std::string ContinueJobPlot(const ContinueJobResult& r) {
  const Branch& branch = r.continuation.branch;
  if (branch.points.empty() || r.job.plot_path.empty()) return "";
  return BranchToSvg(branch, r.job.plot);
}

void WriteContinueJobFiles(const ContinueJobResult& r) {
  // Every output rendered first, then all written together: all or nothing.
  std::vector<OutputFile> outputs;
  const Branch& branch = r.continuation.branch;
  if (!branch.points.empty()) {
    if (!r.job.out.empty()) outputs.push_back({r.job.out, BranchToCsv(branch)});
    if (!r.job.plot_path.empty()) outputs.push_back({r.job.plot_path, ContinueJobPlot(r)});
  }
  if (!r.job.save.empty()) outputs.push_back({r.job.save, BranchToJson(r.document)});
  WriteFilesAtomically(outputs);
}

Json ContinueJobToJson(const ContinueJobResult& r) { return BranchToJsonDocument(r.document); }

// ------------------------------------------------------------------------------------ optimize

ResolvedOptimizeJob ResolveOptimizeJob(const OptimizeJob& o, const ModelRegistry& models) {
  ResolvedOptimizeJob r;
  r.in = ResolveModelInputs(o.model, models);
  const HybridModel& m = *r.in.model;
  OptimizeOptions& options = r.options;
  if (o.objective) options.objective = *o.objective;
  Require(!options.objective.empty(), "--objective is empty; name a stride output of model " +
                                          m.name() + " (e.g. COT)");
  if (options.objective != kMaxAbsMultiplierObjective) {
    try {
      m.OutputIndex(options.objective);  // UnknownName lists the outputs
    } catch (const UnknownName& e) {
      throw UnknownName(std::string(e.what()) + "; or " + kMaxAbsMultiplierObjective +
                        " (the largest Floquet multiplier modulus)");
    }
  }
  Require(!o.vary.empty(), "--vary is empty; name the parameters to vary, comma-separated (e.g. "
                           "--vary sinalphaF_1,cosalphaF_1)");
  for (const std::string& v : o.vary) {
    Require(!v.empty(), "--vary has an empty name; give comma-separated parameter names");
  }
  options.vary = o.vary;
  for (size_t i = 0; i < o.bounds.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      Require(o.bounds[i].name != o.bounds[j].name, [&] {
        return "--bounds is given twice for '" + o.bounds[i].name +
               "'; give one --bounds per parameter";
      });
    }
  }
  options.bounds = o.bounds;
  if (o.algorithm) options.algorithm = *o.algorithm;
  options.periodicity = o.periodicity;
  options.check_gradients = o.check_gradients;
  if (o.max_multiplier) {
    options.max_multiplier = OptionValue(option::kMaxMultiplier, o.max_multiplier, 0, o.places);
  }
  if (o.min_event_rate) {
    options.min_event_rate = OptionValue(option::kMinEventRate, o.min_event_rate, 0, o.places);
  }
  options.initial_step =
      OptionValue(option::kInitialStep, o.initial_step, options.initial_step, o.places);
  options.starts = static_cast<int>(OptionValue(option::kStarts, o.starts, 1, o.places));
  options.seed = static_cast<std::uint64_t>(OptionValue(option::kSeed, o.seed, 1, o.places));
  if (o.threads) options.threads = static_cast<int>(OptionValue(option::kThreads, o.threads, 0, o.places));
  options.max_evaluations =
      static_cast<int>(OptionValue(option::kMaxEvals, o.max_evals, options.max_evaluations, o.places));
  options.cycle.stride_map.simulator = ResolveIntegratorFlags(o.integrator, SimulatorOptions{});
  options.cycle.jacobian = CycleJacobian::kExact;
  options.cycle.stride_map.strides = static_cast<int>(
      OptionValue(option::kCycleStrides, o.strides, options.cycle.stride_map.strides, o.places));
  ResolveShooting(o.shooting, o.segments, o.places, &options.cycle.shooting,
                  &options.cycle.segments);
  if (o.floquet) ApplyFloquetChoice(*o.floquet, &options.cycle);
  std::string why;
  const bool valid = options.IsValid(&why);  // before the message reads `why`
  Require(valid, "invalid optimize options: " + why);
  m.parameters().IndicesOf(options.vary, "model " + m.name());
  for (const ParameterBounds& b : options.bounds) m.parameters().IndexOf(b.name, "model " + m.name());
  return r;
}

OptimizeJobResult RunOptimizeJob(ResolvedOptimizeJob job, const OptimizeCallback& progress) {
  const ModelInputs& in = job.in;
  OptimizeResult r = Optimize(*in.model, in.y0, in.z0, in.p, job.options, progress);
  return {std::move(job), std::move(r)};
}

bool OptimizeJobSucceeded(const OptimizeJobResult& r) { return r.optimize.ok(); }

Json OptimizeJobToJson(const OptimizeJobResult& r) { return OptimizeToJson(*r.job.in.model, r.optimize); }

}  // namespace hybridgait
