// The study runner (hybridgait/study/study_run.h): jobs in order, each start from an earlier job's
// typed result.
#include "hybridgait/study/study_run.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <utility>
#include <variant>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/log.h"
#include "hybridgait/text/atomic_file.h"

namespace hybridgait {
namespace {

constexpr int kExitNumerical = 3;  // the command's exit code of a numerical outcome

using Values = std::vector<std::pair<std::string, double>>;

// Bad input found by a job's own checks, prefixed with where the job is in the file.
template <typename F>
auto WithJobContext(const StudyJob& job, F&& f) {
  try {
    return f();
  } catch (const PlacedInvalidArgument&) {
    throw;  // names its own place (a value's line)
  } catch (const UnknownName& e) {
    throw UnknownName(job.where + ": " + e.what());
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(job.where + ": " + e.what());
  }
}

// (name, value) of every entry of `layout`; false if a value is missing or not finite (no state
// to start from).
bool AppendNamed(const Layout& layout, const Eigen::VectorXd& v, Values* out) {
  if (v.size() != layout.size()) return false;
  for (int i = 0; i < layout.size(); ++i) {
    if (!std::isfinite(v[i])) return false;
    out->emplace_back(layout[i].name, v[i]);
  }
  return true;
}

// The state a model ends in, or {} if it has none.
Values EndState(const HybridModel& m, const Eigen::VectorXd& y, const Eigen::VectorXd& z) {
  Values state;
  if (!AppendNamed(m.continuous_states(), y, &state)) return {};
  if (!AppendNamed(m.discrete_states(), z, &state)) return {};
  return state;
}

// A successful continue job, for the jobs that start from one of its points.
struct BranchStart {
  Branch branch;
  Values parameters;  // what the job ran with
  Values discrete;    // the discrete state of every point
};

// The start at the branch point `job` chooses (start_point or start_near); empty, or why there
// is no such point (a numerical outcome: the branch is known only once it has run).
std::string BranchPointStart(const BranchStart& b, const StudyJob& job, StudyJobStart* start) {
  const std::vector<BranchPoint>& points = b.branch.points;
  const long n = static_cast<long>(points.size());
  long k = -1;
  if (job.start_point) {
    k = *job.start_point < 0 ? n + *job.start_point : *job.start_point;
    if (k < 0 || k >= n) {
      return "branch '" + job.start + "' has " + std::to_string(n) + " points, so start_point = " +
             std::to_string(*job.start_point) + " is none of them";
    }
  } else if (job.start_near) {
    double best = 0;
    for (long i = 0; i < n; ++i) {
      const double v = points[static_cast<size_t>(i)].parameter;
      if (!std::isfinite(v)) continue;
      const double d = std::abs(v - *job.start_near);
      if (k < 0 || d < best) {
        k = i;
        best = d;
      }
    }
    if (k < 0) return "branch '" + job.start + "' has no point with a finite " + b.branch.parameter;
  }
  const BranchPoint& q = points[static_cast<size_t>(k)];
  start->state.clear();
  const std::vector<std::string>& names = b.branch.state_names;
  bool finite = q.data.state.size() == static_cast<Eigen::Index>(names.size()) && !names.empty();
  for (size_t i = 0; finite && i < names.size(); ++i) {
    const double v = q.data.state[static_cast<Eigen::Index>(i)];
    finite = std::isfinite(v);
    start->state.emplace_back(names[i], v);
  }
  if (!finite || !std::isfinite(q.parameter)) {
    start->state.clear();
    return "point " + std::to_string(k) + " of branch '" + job.start + "' has no finite state";
  }
  for (const auto& z : b.discrete) start->state.push_back(z);
  start->parameters = MergeValues(b.parameters, {{b.branch.parameter, q.parameter}});
  return "";
}

// A finished sweep, for the jobs that start from one of its points.
struct FinishedSweep {
  SweepResult sweep;
  Values parameters;  // what the job ran with (the swept ones at their first values)
};

// The start at the sweep point `job` chooses (start_point: a grid index; start_near: for one
// swept parameter, the point whose value is nearest); empty, or why there is none (the sweep's
// points are known only once it has run).
std::string SweepPointStart(const FinishedSweep& w, const StudyJob& job, StudyJobStart* start) {
  const SweepResult& r = w.sweep;
  const long n = static_cast<long>(r.points.size());
  long k = -1;
  if (job.start_point) {
    k = *job.start_point < 0 ? n + *job.start_point : *job.start_point;
    if (k < 0 || k >= n) {
      return "sweep '" + job.start + "' has " + std::to_string(n) + " points, so start_point = " +
             std::to_string(*job.start_point) + " is none of them";
    }
  } else if (job.start_near && r.values.size() == 1) {
    double best = 0;
    for (long i = 0; i < n; ++i) {
      const double d = std::abs(r.values[0][static_cast<size_t>(i)] - *job.start_near);
      if (k < 0 || d < best) {
        k = i;
        best = d;
      }
    }
  }
  if (k < 0) return "sweep '" + job.start + "' has no such point";
  const SweepPoint& q = r.points[static_cast<size_t>(k)];
  if (!q.converged()) {
    return "point " + std::to_string(k) + " of sweep '" + job.start + "' has no cycle (" +
           ToString(q.status) + ")";
  }
  start->state.clear();
  Values state;
  bool finite = q.state.size() == static_cast<Eigen::Index>(r.state_names.size()) &&
                q.discrete_state.size() == static_cast<Eigen::Index>(r.discrete_state_names.size());
  for (size_t i = 0; finite && i < r.state_names.size(); ++i) {
    const double v = q.state[static_cast<Eigen::Index>(i)];
    finite = std::isfinite(v);
    state.emplace_back(r.state_names[i], v);
  }
  for (size_t i = 0; finite && i < r.discrete_state_names.size(); ++i) {
    const double v = q.discrete_state[static_cast<Eigen::Index>(i)];
    finite = std::isfinite(v);
    state.emplace_back(r.discrete_state_names[i], v);
  }
  if (!finite || q.values.size() != r.parameters.size()) {
    return "point " + std::to_string(k) + " of sweep '" + job.start + "' has no finite state";
  }
  Values swept;
  for (size_t a = 0; a < r.parameters.size(); ++a) swept.emplace_back(r.parameters[a], q.values[a]);
  start->state = std::move(state);
  start->parameters = MergeValues(w.parameters, swept);
  return "";
}

// Removes `path` if it is an earlier run's regular file. Anything else keeps the output-path rules
// of --out (README): a symbolic link stays a link to the file written, a FIFO or device is written
// to, and a directory or a read-only file is refused by CheckWritablePath before any job runs.
void RemoveStale(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::symlink_status(path, ec).type() != std::filesystem::file_type::regular) return;
  std::filesystem::remove(path, ec);
}

bool FileExists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

std::string StringField(const Json& doc, const char* key) {
  return doc.contains(key) && doc[key].is_string() ? doc[key].get<std::string>() : "";
}

}  // namespace

bool IsGridJob(const StudyJob& job) {
  return job.kind == StudyJobKind::kSweep || job.kind == StudyJobKind::kBasin ||
         job.kind == StudyJobKind::kOrbitDiagram;
}

ModelInputOptions StudyModelInputs(const Study& s, const StudyJob* job, const StudyJobStart* start) {
  ModelInputOptions m;
  m.model = s.model;
  if (start != nullptr) {
    // The state an earlier job ended in, exactly: every state given, nothing recomputed.
    m.set_values = MergeValues(start->parameters, job->set);
    m.init_values = start->state;
    m.raw_init = true;
  } else {
    m.set_values = job != nullptr ? JobSet(s, *job) : s.set;
    m.init_values = job != nullptr ? JobInit(s, *job) : s.init;
    m.raw_init = s.raw_init;
  }
  return m;
}

IntegratorFlags StudyIntegratorFlags(const StudyIntegrator& i) { return i; }

std::vector<std::string> StudyJobExtensions(const StudyJob& job) {
  switch (job.kind) {
    case StudyJobKind::kFindCycle: return {".json"};
    case StudyJobKind::kSimulate: return {".json", ".csv"};
    case StudyJobKind::kContinue:
    case StudyJobKind::kBifurcationDiagram:
    case StudyJobKind::kBifurcationCurve: return {".json", ".csv", ".svg"};
    case StudyJobKind::kOptimize: return {".json"};
    case StudyJobKind::kOptimalGaits: return {".json", ".csv", ".svg"};
    case StudyJobKind::kSweep:
    case StudyJobKind::kBasin:
    case StudyJobKind::kOrbitDiagram: return {".json", ".csv", ".svg"};
  }
  return {};
}

GridJobInputs GridInputs(const ModelInputs& in) {
  GridJobInputs g;
  g.model = in.model.get();
  g.p = in.p;
  g.y0 = in.y0;
  g.z0 = in.z0;
  return g;
}

namespace {

// The job resolved once, from the study's [set] / [init] with its own (a start's state comes when
// it runs) and its integrator; output paths are the job's file names (RunStudy adds the
// directory).
ResolvedStudyJob ResolveStudyJob(const Study& s, const StudyJob& job, const ModelRegistry& models) {
  const ModelInputOptions model = StudyModelInputs(s, &job, nullptr);
  const IntegratorFlags integrator = JobIntegrator(s, job);
  const auto with_inputs = [&](auto x) {
    x.model = model;
    x.integrator = integrator;
    return x;
  };
  switch (job.kind) {
    case StudyJobKind::kSimulate: {
      SimulateJob x = with_inputs(job.As<SimulateJob>());
      x.out = job.name + ".csv";
      return ResolveSimulateJob(x, models, false);
    }
    case StudyJobKind::kFindCycle:
      return ResolveFindCycleJob(with_inputs(job.As<FindCycleJob>()), models);
    case StudyJobKind::kContinue: {
      ContinueJob x = with_inputs(job.As<ContinueJob>());
      x.out = job.name + ".csv";
      x.plot = job.name + ".svg";
      return ResolveContinueJob(x, models, false);
    }
    case StudyJobKind::kOptimize:
      return ResolveOptimizeJob(with_inputs(job.As<OptimizeJob>()), models);
    case StudyJobKind::kOptimalGaits: {
      OptimalGaitsJob x = job.As<OptimalGaitsJob>();
      x.optimize = with_inputs(x.optimize);
      ResolvedOptimalGaitsJob r = ResolveOptimalGaitsJob(x, models);
      r.out = job.name + ".csv";
      r.plot = job.name + ".svg";
      return r;
    }
    case StudyJobKind::kBifurcationDiagram: {
      BifurcationsJob x = job.As<BifurcationsJob>();
      x.branch.model = model;
      x.branch.integrator = integrator;
      x.out = job.name + ".csv";
      x.plot = job.name + ".svg";
      return ResolveBifurcationsJob(x, models, false);
    }
    case StudyJobKind::kBifurcationCurve: {
      CurveJob x = with_inputs(job.As<CurveJob>());
      x.out = job.name + ".csv";
      x.plot = job.name + ".svg";
      return ResolveCurveJob(x, models, false);
    }
    case StudyJobKind::kSweep:
    case StudyJobKind::kBasin:
    case StudyJobKind::kOrbitDiagram:
      break;
  }
  ResolvedGridJob g;
  g.in = ResolveModelInputs(model, models);
  g.sim = ResolveIntegratorFlags(integrator, SimulatorOptions{});
  CheckGridJob(job, GridInputs(g.in), g.sim);
  return g;
}

}  // namespace

CheckedStudy CheckStudy(const Study& s, const ModelRegistry& models) {
  // The model's values as the study sets them (parameter ranges included), the study's
  // integrator (a job may override all of it; the report shows it), then every job through the
  // job layer's checks.
  try {
    ResolveModelInputs(StudyModelInputs(s, nullptr, nullptr), models);
    ResolveIntegratorFlags(s.integrator, SimulatorOptions{});
  } catch (const PlacedInvalidArgument&) {
    throw;
  } catch (const UnknownName& e) {
    throw UnknownName(s.file + ": [set] / [init]: " + e.what());
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(s.file + ": [set] / [init]: " + e.what());
  }
  CheckedStudy checked;
  for (const StudyJob& job : s.jobs) {
    checked.jobs.push_back(WithJobContext(job, [&] { return ResolveStudyJob(s, job, models); }));
  }
  return checked;
}

Json StudySummaryJson(const Study& s, const std::string& dir,
                      const std::vector<StudyJobRecord>& records, StudyStatus status) {
  Json j;
  j["study"] = s.name;
  j["file"] = s.file;
  j["description"] = s.description;
  j["model"] = s.model;
  j["out"] = dir;
  j["status"] = ToString(status);
  Json jobs = Json::array();
  for (size_t k = 0; k < s.jobs.size(); ++k) {
    const StudyJob& job = s.jobs[k];
    const StudyJobRecord& r = records[k];
    Json e;
    e["name"] = job.name;
    e["kind"] = ToString(job.kind);
    e["start"] = job.start.empty() ? Json(nullptr) : Json(job.start);
    e["status"] = ToString(r.status);
    e["exit_code"] = r.exit_code;
    e["result_status"] = r.result_status;
    Json files = Json::object();
    for (const auto& [kind, name] : r.files) files[kind] = name;
    e["files"] = std::move(files);
    e["message"] = r.message;
    jobs.push_back(std::move(e));
  }
  j["jobs"] = std::move(jobs);
  return j;
}

namespace {

// What later jobs start from, by the name of the job that gave it.
struct Starts {
  std::map<std::string, StudyJobStart> end_states;  // an end state with its parameters
  std::map<std::string, BranchStart> branches;      // a continue job's branch
  std::map<std::string, FinishedSweep> sweeps;      // a sweep's points
};

// ---- Per job type: completion with the start and the directory, run, files and document,
// success, and what later jobs start from. RunResolvedJob below is the same for every type.

void SetInputs(ResolvedSimulateJob* j, ModelInputs in) { j->in = std::move(in); }
void SetInputs(ResolvedFindCycleJob* j, ModelInputs in) { j->in = std::move(in); }
void SetInputs(ResolvedContinueJob* j, ModelInputs in) { SetContinueInputs(j, std::move(in)); }
void SetInputs(ResolvedOptimizeJob* j, ModelInputs in) { j->in = std::move(in); }
void SetInputs(ResolvedBifurcationsJob* j, ModelInputs in) {
  SetContinueInputs(&j->branch, std::move(in));
}
void SetInputs(ResolvedCurveJob* j, ModelInputs in) { j->in = std::move(in); }
void SetInputs(ResolvedOptimalGaitsJob* j, ModelInputs in) { j->optimize.in = std::move(in); }

void SetDirectory(ResolvedSimulateJob* j, const std::string& prefix) { j->out = prefix + j->out; }
void SetDirectory(ResolvedFindCycleJob*, const std::string&) {}
void SetDirectory(ResolvedContinueJob* j, const std::string& prefix) {
  j->out = prefix + j->out;
  j->plot_path = prefix + j->plot_path;
}
void SetDirectory(ResolvedOptimizeJob*, const std::string&) {}
void SetDirectory(ResolvedBifurcationsJob* j, const std::string& prefix) {
  j->out = prefix + j->out;
  j->plot_path = prefix + j->plot_path;
}
void SetDirectory(ResolvedOptimalGaitsJob* j, const std::string& prefix) {
  j->out = prefix + j->out;
  j->plot = prefix + j->plot;
}
void SetDirectory(ResolvedCurveJob* j, const std::string& prefix) {
  j->out = prefix + j->out;
  j->plot = prefix + j->plot;
}

SimulateJobResult Run(ResolvedSimulateJob j) { return RunSimulateJob(std::move(j)); }
FindCycleJobResult Run(ResolvedFindCycleJob j) { return RunFindCycleJob(std::move(j)); }
ContinueJobResult Run(ResolvedContinueJob j) { return RunContinueJob(std::move(j)); }
// A study logs one line per job, not per evaluation.
OptimizeJobResult Run(ResolvedOptimizeJob j) { return RunOptimizeJob(std::move(j)); }
BifurcationsJobResult Run(ResolvedBifurcationsJob j) { return RunBifurcationsJob(std::move(j)); }
CurveJobResult Run(ResolvedCurveJob j) { return RunCurveJob(std::move(j)); }
OptimalGaitsJobResult Run(ResolvedOptimalGaitsJob j) { return RunOptimalGaitsJob(std::move(j)); }

// The job's files other than NAME.json (written only by the writer), and its document.
Json Render(const SimulateJobResult& r, bool writer) {
  return SimulateJobToJson(r, writer ? WriteSimulateJobFiles(r) : SamplesReport{});
}
Json Render(const FindCycleJobResult& r, bool) { return FindCycleJobToJson(r); }
Json Render(const ContinueJobResult& r, bool writer) {
  if (writer) WriteContinueJobFiles(r);
  return ContinueJobToJson(r);
}
Json Render(const OptimizeJobResult& r, bool) { return OptimizeJobToJson(r); }
Json Render(const BifurcationsJobResult& r, bool writer) {
  if (writer) WriteBifurcationsJobFiles(r);
  return BifurcationsJobToJson(r);
}
Json Render(const OptimalGaitsJobResult& r, bool writer) {
  if (writer) WriteOptimalGaitsJobFiles(r);
  return OptimalGaitsJobToJson(r);
}
Json Render(const CurveJobResult& r, bool writer) {
  if (writer) WriteCurveJobFiles(r);
  return CurveJobToJson(r);
}

bool Succeeded(const SimulateJobResult& r) { return SimulateJobSucceeded(r); }
bool Succeeded(const FindCycleJobResult& r) { return FindCycleJobSucceeded(r); }
bool Succeeded(const ContinueJobResult& r) { return ContinueJobSucceeded(r); }
bool Succeeded(const OptimizeJobResult& r) { return OptimizeJobSucceeded(r); }
bool Succeeded(const BifurcationsJobResult& r) { return BifurcationsJobSucceeded(r); }
bool Succeeded(const CurveJobResult& r) { return CurveJobSucceeded(r); }
bool Succeeded(const OptimalGaitsJobResult& r) { return OptimalGaitsJobSucceeded(r); }

// A successful job's start for later jobs; `parameters` are what it ran with.
void Keep(const SimulateJobResult& r, const std::string& name, const Values& parameters, Starts* s) {
  Values end = EndState(*r.job.in.model, r.simulation.y_final, r.simulation.z_final);
  if (!end.empty()) s->end_states[name] = {std::move(end), parameters};
}
void Keep(const FindCycleJobResult& r, const std::string& name, const Values& parameters, Starts* s) {
  Values end = EndState(*r.job.in.model, r.cycle.state, r.cycle.discrete_state);
  if (!end.empty()) s->end_states[name] = {std::move(end), parameters};
}
void Keep(const ContinueJobResult& r, const std::string& name, const Values& parameters, Starts* s) {
  // The branch's discrete state is the one its start had, at every point.
  const HybridModel& m = *r.job.in.model;
  BranchStart b{r.document.branch, parameters, {}};
  for (int i = 0; i < m.nz(); ++i) b.discrete.emplace_back(m.discrete_states()[i].name, r.job.in.z0[i]);
  s->branches[name] = std::move(b);
}
void Keep(const OptimizeJobResult& r, const std::string& name, const Values& parameters, Starts* s) {
  // The optimized gait, with the optimized values of the varied parameters.
  const OptimizeResult& o = r.optimize;
  Values end = EndState(*r.job.in.model, o.cycle.state, o.cycle.discrete_state);
  Values optimized;
  for (size_t i = 0; i < o.varied.size(); ++i) {
    const auto at = static_cast<Eigen::Index>(i);
    if (at < o.final_values.size()) optimized.emplace_back(o.varied[i], o.final_values[at]);
  }
  if (!end.empty() && optimized.size() == o.varied.size()) {
    s->end_states[name] = {std::move(end), MergeValues(parameters, optimized)};
  }
}

// No job starts from a bifurcation diagram (its branches are many; a continue job gives one).
void Keep(const BifurcationsJobResult&, const std::string&, const Values&, Starts*) {}
// Nor from a bifurcation curve (its points are bifurcations, not gaits to start a job from).
void Keep(const CurveJobResult&, const std::string&, const Values&, Starts*) {}
// Nor from optimal gaits along a parameter (one optimum per value; an optimize job gives one).
void Keep(const OptimalGaitsJobResult&, const std::string&, const Values&, Starts*) {}

struct JobRun {
  Json document;
  bool ok = false;
  StudyJobResult result;
};

// A simulate, find_cycle, continue or optimize job as CheckStudy resolved it: completed with the
// start's inputs (if it has a start) and the directory, run, rendered, and kept for later jobs.
template <typename Resolved>
JobRun RunResolvedJob(Resolved job, const std::string& name, const ModelInputOptions* start_inputs,
                      const ModelRegistry& models, const std::string& prefix, bool writer,
                      const Values& parameters, Starts* starts) {
  if (start_inputs != nullptr) SetInputs(&job, ResolveModelInputs(*start_inputs, models));
  SetDirectory(&job, prefix);
  auto r = Run(std::move(job));
  JobRun out{Render(r, writer), Succeeded(r), {}};
  if (out.ok) Keep(r, name, parameters, starts);
  out.result = std::move(r);
  return out;
}

// The call operators of several lambdas as one visitor (std::visit).
template <typename... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <typename... F>
Overloaded(F...) -> Overloaded<F...>;

// One run of a study's jobs, in order, each from the results of the ones before.
class StudyRunner {
 public:
  StudyRunner(const Study& s, const ModelRegistry& models, const StudyRunOptions& run,
              std::vector<std::string>* written)
      : s_(s), models_(models), run_(run), written_(written), prefix_(run.dir + "/") {}

  StudyOutcome Run(CheckedStudy checked);

 private:
  // Every output path of every job checked, before the first job runs; the summary and the report
  // listed as this run's.
  void ClaimOutputs() {
    CheckWritablePath(prefix_ + "summary.json");
    CheckWritablePath(prefix_ + "index.html");
    for (const StudyJob& job : s_.jobs) {
      for (const std::string& ext : StudyJobExtensions(job)) CheckWritablePath(prefix_ + job.name + ext);
    }
    written_->push_back(prefix_ + "summary.json");
    // An earlier run's report would describe that run; this run's report is removed with the rest
    // if the run fails part-way.
    written_->push_back(prefix_ + "index.html");
    RemoveStale(prefix_ + "index.html");
  }

  void WriteSummary(StudyStatus state) const {
    if (run_.writer) {
      WriteFileAtomically(prefix_ + "summary.json",
                          DumpJson(StudySummaryJson(s_, run_.dir, outcome_.records, state)));
    }
  }

  // The job's start from an earlier job's result: *start is null for a job without one, *point
  // holds a branch's or a sweep's point. Returns why there is none ("" if there is).
  std::string FindStart(const StudyJob& job, StudyJobStart* point,
                        const StudyJobStart** start) const {
    *start = nullptr;
    if (job.start.empty()) return "";
    const auto found = starts_.end_states.find(job.start);
    const auto branch = starts_.branches.find(job.start);
    const auto sweep = starts_.sweeps.find(job.start);
    if (branch != starts_.branches.end()) {
      *start = point;
      return BranchPointStart(branch->second, job, point);
    }
    if (sweep != starts_.sweeps.end()) {
      *start = point;
      return SweepPointStart(sweep->second, job, point);
    }
    if (found != starts_.end_states.end()) {
      *start = &found->second;
      return "";
    }
    return "job '" + job.start + "', which it starts from, did not succeed";
  }

  // The parameters the job runs with, as assignments, for the jobs that start from it.
  Values Parameters(const StudyJob& job, const StudyJobStart* start) const {
    return start != nullptr ? MergeValues(start->parameters, job.set) : JobSet(s_, job);
  }

  // A sweep, basin or orbit diagram: run by run_.run_grid (or here), its files written together.
  void RunGrid(const StudyJob& job, ResolvedGridJob* grid, const StudyJobStart* start,
               StudyJobRecord* record, StudyJobResult* typed) {
    // The inputs from the start (resolved when the job runs).
    const ModelInputOptions start_inputs = StudyModelInputs(s_, &job, start);
    const Values parameters = Parameters(job, start);
    const std::string checkpoint = GridCheckpointPath(run_.dir, job);
    outcome_.checkpoints.push_back(checkpoint);
    GridJobFiles files;
    WithJobContext(job, [&] {
      if (start != nullptr) grid->in = ResolveModelInputs(start_inputs, models_);
      const ModelInputs& in = grid->in;
      GridJobResult result;
      if (run_.run_grid) {
        result = run_.run_grid(job, in, grid->sim, checkpoint);
      } else {
        GridJobRun g;
        g.checkpoint = checkpoint;
        result = RunGridJob(job, GridInputs(in), grid->sim, g);
      }
      files = RenderGridJob(job, *in.model, result);
      if (job.kind == StudyJobKind::kSweep) {
        // The parameters it ran with, for the jobs that start from one of its points.
        starts_.sweeps[job.name] = {result.sweep, parameters};
      }
      *typed = std::move(result);
      return 0;
    });
    if (run_.writer) {
      WriteFilesAtomically({{prefix_ + job.name + ".json", DumpJson(files.document)},
                            {prefix_ + job.name + ".csv", files.csv},
                            {prefix_ + job.name + ".svg", files.svg}});
    }
    for (const std::string& ext : StudyJobExtensions(job)) {
      record->files.emplace_back(ext.substr(1), job.name + ext);
    }
    record->exit_code = 0;
    record->status = StudyJobStatus::kOk;
    record->result_status = "complete";
  }

  // A simulate, find_cycle, continue, optimize or bifurcations job: its document written, the
  // files it made listed.
  template <typename Resolved>
  void RunOther(const StudyJob& job, Resolved resolved, const StudyJobStart* start,
                StudyJobRecord* record, StudyJobResult* typed) {
    const ModelInputOptions start_inputs = StudyModelInputs(s_, &job, start);
    const ModelInputOptions* from_start = start != nullptr ? &start_inputs : nullptr;
    const Values parameters = Parameters(job, start);
    // Bad input found only now (an output that cannot be written after all) names the job.
    JobRun ran = WithJobContext(job, [&] {
      return RunResolvedJob(std::move(resolved), job.name, from_start, models_, prefix_,
                            run_.writer, parameters, &starts_);
    });
    record->exit_code = ran.ok ? 0 : kExitNumerical;
    if (run_.writer) WriteFileAtomically(prefix_ + job.name + ".json", DumpJson(ran.document));
    for (const std::string& ext : StudyJobExtensions(job)) {
      if (!run_.writer || FileExists(prefix_ + job.name + ext)) {
        record->files.emplace_back(ext.substr(1), job.name + ext);
      }
    }
    record->result_status = StringField(ran.document, "status");
    record->message = StringField(ran.document, "message");
    record->status = ran.ok ? StudyJobStatus::kOk : StudyJobStatus::kFailed;
    if (!ran.ok) status_ = StudyStatus::kFailed;
    *typed = std::move(ran.result);
  }

  const Study& s_;
  const ModelRegistry& models_;
  const StudyRunOptions& run_;
  std::vector<std::string>* written_;
  const std::string prefix_;
  Starts starts_;
  StudyOutcome outcome_;
  StudyStatus status_ = StudyStatus::kOk;
};

StudyOutcome StudyRunner::Run(CheckedStudy checked) {
  outcome_.records.resize(s_.jobs.size());
  outcome_.results.resize(s_.jobs.size());
  if (run_.writer) ClaimOutputs();
  for (size_t k = 0; k < s_.jobs.size(); ++k) {
    const StudyJob& job = s_.jobs[k];
    StudyJobRecord& record = outcome_.records[k];
    StudyJobResult& typed = outcome_.results[k];
    // Files of an earlier run in the same directory would look like results of this one.
    if (run_.writer) {
      for (const std::string& ext : StudyJobExtensions(job)) {
        written_->push_back(prefix_ + job.name + ext);
        RemoveStale(written_->back());
      }
    }
    StudyJobStart point;  // a branch or sweep point's start
    const StudyJobStart* start = nullptr;
    const std::string why = FindStart(job, &point, &start);
    if (!why.empty()) {
      record.status = StudyJobStatus::kSkipped;
      record.exit_code = kExitNumerical;
      record.message = "skipped: " + why;
      status_ = StudyStatus::kFailed;
    } else {
      Logger().info("study {}: job {} ({})", s_.name, job.name, ToString(job.kind));
      std::visit(Overloaded{[&](ResolvedGridJob& grid) { RunGrid(job, &grid, start, &record, &typed); },
                            [&](auto& other) -> void {
                              RunOther(job, std::move(other), start, &record, &typed);
                            }},
                 checked.jobs[k]);
    }
    WriteSummary(StudyStatus::kRunning);
  }
  outcome_.status = status_;
  outcome_.summary = StudySummaryJson(s_, run_.dir, outcome_.records, status_);
  if (run_.writer) WriteFileAtomically(prefix_ + "summary.json", DumpJson(outcome_.summary));
  return std::move(outcome_);
}

}  // namespace

StudyOutcome RunStudy(const Study& s, const ModelRegistry& models, const StudyRunOptions& run,
                      std::vector<std::string>* written) {
  return RunStudy(s, CheckStudy(s, models), models, run, written);
}

StudyOutcome RunStudy(const Study& s, CheckedStudy checked, const ModelRegistry& models,
                      const StudyRunOptions& run, std::vector<std::string>* written) {
  Require(checked.jobs.size() == s.jobs.size(),
          "RunStudy: the checked study has " + std::to_string(checked.jobs.size()) +
              " jobs, the study " + std::to_string(s.jobs.size()) + "; give CheckStudy's result "
              "for this study");
  return StudyRunner(s, models, run, written).Run(std::move(checked));
}

}  // namespace hybridgait
