// The study runner (hybridgait/io/study_run.h): jobs in order, each start from an earlier job's
// typed result.
#include "hybridgait/io/study_run.h"

#include <cmath>
#include <filesystem>
#include <map>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/log.h"
#include "hybridgait/io/atomic_file.h"

namespace hybridgait {
namespace {

constexpr int kExitNumerical = 3;  // the command's exit code of a numerical outcome

using Values = std::vector<std::pair<std::string, double>>;

// Bad input found by a job's own checks, prefixed with where the job is in the file.
template <typename F>
auto WithJobContext(const StudyJob& job, F&& f) {
  try {
    return f();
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

// Removes `path` if it is there (an earlier run's file); a failure shows when it is written.
void RemoveStale(const std::string& path) {
  std::error_code ec;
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

IntegratorFlags StudyIntegratorFlags(const StudyIntegrator& i) {
  IntegratorFlags f;
  f.rtol = i.rtol;
  f.atol = i.atol;
  f.t_max = i.t_max;
  f.method = i.method;
  return f;
}

StudyJobDescription DescribeStudyJob(const Study& s, const StudyJob& job,
                                     const StudyJobStart* start, const std::string& path_prefix) {
  StudyJobDescription o;
  const ModelInputOptions model = StudyModelInputs(s, &job, start);
  const IntegratorFlags integrator = StudyIntegratorFlags(JobIntegrator(s, job));
  const std::string base = path_prefix + job.name;
  switch (job.kind) {
    case StudyJobKind::kSimulate: {
      SimulateJob& x = o.simulate;
      x.model = model;
      x.integrator = integrator;
      x.strides = job.strides;
      x.max_events = job.max_events;
      x.output_interval = job.output_interval;
      x.out = base + ".csv";
      break;
    }
    case StudyJobKind::kFindCycle: {
      FindCycleJob& x = o.find_cycle;
      x.model = model;
      x.integrator = integrator;
      x.free = job.free;
      x.periodic = job.periodic;
      if (!job.floquet.empty()) x.floquet = job.floquet;
      x.fixed_period = job.fixed_period;
      x.strides = job.strides;
      x.max_iterations = job.max_iterations;
      x.residual_tolerance = job.residual_tolerance;
      break;
    }
    case StudyJobKind::kContinue: {
      ContinueJob& x = o.continue_;
      x.model = model;
      x.integrator = integrator;
      x.param = job.param;
      x.to = job.to;
      x.from = job.from;
      x.step = job.step;
      x.max_step = job.max_step;
      x.max_points = job.max_points;
      x.plot_y = job.plot_y;
      x.out = base + ".csv";
      x.plot = base + ".svg";
      break;
    }
    case StudyJobKind::kOptimize: {
      OptimizeJob& x = o.optimize;
      x.model = model;
      x.integrator = integrator;
      if (!job.objective.empty()) x.objective = job.objective;
      x.vary = job.vary;
      for (const StudyJob::Bounds& b : job.bounds) x.bounds.push_back({b.name, b.lower, b.upper});
      if (!job.algorithm.empty()) x.algorithm = job.algorithm;
      x.max_evals = job.max_evals;
      if (!job.floquet.empty()) x.floquet = job.floquet;
      break;
    }
    case StudyJobKind::kSweep:
    case StudyJobKind::kBasin:
    case StudyJobKind::kOrbitDiagram:
      break;  // the grid runner's (study_grid.h)
  }
  return o;
}

std::vector<std::string> StudyJobExtensions(const StudyJob& job) {
  switch (job.kind) {
    case StudyJobKind::kFindCycle: return {".json"};
    case StudyJobKind::kSimulate: return {".json", ".csv"};
    case StudyJobKind::kContinue: return {".json", ".csv", ".svg"};
    case StudyJobKind::kOptimize: return {".json"};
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

void CheckStudy(const Study& s, const ModelRegistry& models) {
  // The model's values as the study sets them (parameter ranges included), then every job through
  // the job layer's checks.
  try {
    ResolveModelInputs(StudyModelInputs(s, nullptr, nullptr), models);
  } catch (const UnknownName& e) {
    throw UnknownName(s.file + ": [set] / [init]: " + e.what());
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(s.file + ": [set] / [init]: " + e.what());
  }
  for (const StudyJob& job : s.jobs) {
    WithJobContext(job, [&] {
      if (IsGridJob(job)) {
        const ModelInputs in = ResolveModelInputs(StudyModelInputs(s, &job, nullptr), models);
        CheckGridJob(job, GridInputs(in),
                     ResolveIntegratorFlags(StudyIntegratorFlags(JobIntegrator(s, job)),
                                            SimulatorOptions{}));
        return 0;
      }
      const StudyJobDescription d = DescribeStudyJob(s, job, nullptr, "");
      switch (job.kind) {
        case StudyJobKind::kSimulate: ResolveSimulateJob(d.simulate, models, false); break;
        case StudyJobKind::kFindCycle: ResolveFindCycleJob(d.find_cycle, models); break;
        case StudyJobKind::kContinue: ResolveContinueJob(d.continue_, models, false); break;
        case StudyJobKind::kOptimize: ResolveOptimizeJob(d.optimize, models); break;
        default: break;
      }
      return 0;
    });
  }
}

Json StudySummaryJson(const Study& s, const std::string& dir,
                      const std::vector<StudyJobRecord>& records, const std::string& status) {
  Json j;
  j["study"] = s.name;
  j["file"] = s.file;
  j["description"] = s.description;
  j["model"] = s.model;
  j["out"] = dir;
  j["status"] = status;
  Json jobs = Json::array();
  for (size_t k = 0; k < s.jobs.size(); ++k) {
    const StudyJob& job = s.jobs[k];
    const StudyJobRecord& r = records[k];
    Json e;
    e["name"] = job.name;
    e["kind"] = ToString(job.kind);
    e["start"] = job.start.empty() ? Json(nullptr) : Json(job.start);
    e["status"] = r.status;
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

StudyOutcome RunStudy(const Study& s, const ModelRegistry& models, const StudyRunOptions& run,
                      std::vector<std::string>* written) {
  const bool writer = run.writer;
  const std::string& dir = run.dir;
  StudyOutcome outcome;
  std::vector<StudyJobRecord>& records = outcome.records;
  records.resize(s.jobs.size());
  std::map<std::string, StudyJobStart> end_states;  // job name -> its end state
  std::map<std::string, BranchStart> branches;      // continue job name -> its branch
  std::map<std::string, FinishedSweep> sweeps;      // sweep job name -> its points
  std::string status = "ok";
  const std::string prefix = dir + "/";
  auto write_summary = [&](const std::string& state) {
    if (writer) WriteFileAtomically(prefix + "summary.json", DumpJson(StudySummaryJson(s, dir, records, state)));
  };
  if (writer) {
    // Every output path of every job, before the first job runs.
    CheckWritablePath(prefix + "summary.json");
    for (const StudyJob& job : s.jobs) {
      for (const std::string& ext : StudyJobExtensions(job)) CheckWritablePath(prefix + job.name + ext);
    }
    written->push_back(prefix + "summary.json");
    // An earlier run's report would describe that run; this run's report is removed with the rest
    // if the run fails part-way.
    written->push_back(prefix + "index.html");
    RemoveStale(prefix + "index.html");
  }
  for (size_t k = 0; k < s.jobs.size(); ++k) {
    const StudyJob& job = s.jobs[k];
    StudyJobRecord& record = records[k];
    const std::vector<std::string> extensions = StudyJobExtensions(job);
    // Files of an earlier run in the same directory would look like results of this one.
    if (writer) {
      for (const std::string& ext : extensions) {
        written->push_back(prefix + job.name + ext);
        RemoveStale(written->back());
      }
    }

    const StudyJobStart* start = nullptr;
    StudyJobStart point;  // a branch point's start
    if (!job.start.empty()) {
      const auto found = end_states.find(job.start);
      const auto branch = branches.find(job.start);
      const auto sweep = sweeps.find(job.start);
      std::string why;
      if (branch != branches.end()) {
        why = BranchPointStart(branch->second, job, &point);
        start = &point;
      } else if (sweep != sweeps.end()) {
        why = SweepPointStart(sweep->second, job, &point);
        start = &point;
      } else if (found != end_states.end()) {
        start = &found->second;
      } else {
        why = "job '" + job.start + "', which it starts from, did not succeed";
      }
      if (!why.empty()) {
        record.status = "skipped";
        record.exit_code = kExitNumerical;
        record.message = "skipped: " + why;
        status = "failed";
        write_summary("running");
        continue;
      }
    }
    Logger().info("study {}: job {} ({})", s.name, job.name, ToString(job.kind));
    if (IsGridJob(job)) {
      const std::string checkpoint = prefix + job.name + ".checkpoint";
      outcome.checkpoints.push_back(checkpoint);
      GridJobFiles files;
      WithJobContext(job, [&] {
        const ModelInputs in = ResolveModelInputs(StudyModelInputs(s, &job, start), models);
        const SimulatorOptions sim =
            ResolveIntegratorFlags(StudyIntegratorFlags(JobIntegrator(s, job)), SimulatorOptions{});
        GridJobResult result;
        if (run.run_grid) {
          result = run.run_grid(job, in, sim, checkpoint);
        } else {
          GridJobRun grid;
          grid.checkpoint = checkpoint;
          result = RunGridJob(job, GridInputs(in), sim, grid);
        }
        files = RenderGridJob(job, *in.model, result);
        if (job.kind == StudyJobKind::kSweep) {
          // The parameters it ran with, for the jobs that start from one of its points.
          const Values parameters =
              start != nullptr ? MergeValues(start->parameters, job.set) : JobSet(s, job);
          sweeps[job.name] = {std::move(result.sweep), parameters};
        }
        return 0;
      });
      if (writer) {
        WriteFilesAtomically({{prefix + job.name + ".json", DumpJson(files.document)},
                              {prefix + job.name + ".csv", files.csv},
                              {prefix + job.name + ".svg", files.svg}});
      }
      for (const std::string& ext : extensions) record.files.emplace_back(ext.substr(1), job.name + ext);
      record.exit_code = 0;
      record.status = "ok";
      record.result_status = "complete";
      write_summary("running");
      continue;
    }

    // The parameters this job runs with, as assignments, for the jobs that start from it.
    const Values parameters = start != nullptr ? MergeValues(start->parameters, job.set)
                                               : JobSet(s, job);
    const StudyJobDescription d = DescribeStudyJob(s, job, start, prefix);
    Json doc;
    bool ok = false;
    // Bad input found only now (an output that cannot be written after all) names the job.
    WithJobContext(job, [&] {
      switch (job.kind) {
        case StudyJobKind::kSimulate: {
          ResolvedSimulateJob resolved =
              ResolveSimulateJob(d.simulate, models);
          const SimulateJobResult r = RunSimulateJob(std::move(resolved));
          const SamplesReport samples = writer ? WriteSimulateJobFiles(r) : SamplesReport{};
          doc = SimulateJobToJson(r, samples);
          ok = SimulateJobSucceeded(r);
          if (ok) {
            Values end = EndState(*r.job.in.model, r.simulation.y_final, r.simulation.z_final);
            if (!end.empty()) end_states[job.name] = {std::move(end), parameters};
          }
          break;
        }
        case StudyJobKind::kFindCycle: {
          ResolvedFindCycleJob resolved =
              ResolveFindCycleJob(d.find_cycle, models);
          const FindCycleJobResult r = RunFindCycleJob(std::move(resolved));
          doc = FindCycleJobToJson(r);
          ok = FindCycleJobSucceeded(r);
          if (ok) {
            Values end = EndState(*r.job.in.model, r.cycle.state, r.cycle.discrete_state);
            if (!end.empty()) end_states[job.name] = {std::move(end), parameters};
          }
          break;
        }
        case StudyJobKind::kContinue: {
          ResolvedContinueJob resolved =
              ResolveContinueJob(d.continue_, models);
          const ContinueJobResult r = RunContinueJob(std::move(resolved));
          if (writer) WriteContinueJobFiles(r);
          doc = ContinueJobToJson(r);
          ok = ContinueJobSucceeded(r);
          if (ok) {
            // The branch's discrete state is the one its start had, at every point.
            const HybridModel& m = *r.job.in.model;
            BranchStart b{r.document.branch, parameters, {}};
            for (int i = 0; i < m.nz(); ++i) {
              b.discrete.emplace_back(m.discrete_states()[i].name, r.job.in.z0[i]);
            }
            branches[job.name] = std::move(b);
          }
          break;
        }
        case StudyJobKind::kOptimize: {
          ResolvedOptimizeJob resolved =
              ResolveOptimizeJob(d.optimize, models);
          // A study logs one line per job, not per evaluation.
          const OptimizeJobResult r = RunOptimizeJob(std::move(resolved));
          doc = OptimizeJobToJson(r);
          ok = OptimizeJobSucceeded(r);
          if (ok) {
            // The optimized gait, with the optimized values of the varied parameters.
            const OptimizeResult& o = r.optimize;
            Values end = EndState(*r.job.in.model, o.cycle.state, o.cycle.discrete_state);
            Values optimized;
            for (size_t i = 0; i < o.varied.size(); ++i) {
              const auto at = static_cast<Eigen::Index>(i);
              if (at < o.final_values.size()) optimized.emplace_back(o.varied[i], o.final_values[at]);
            }
            if (!end.empty() && optimized.size() == o.varied.size()) {
              end_states[job.name] = {std::move(end), MergeValues(parameters, optimized)};
            }
          }
          break;
        }
        default:
          break;
      }
      return 0;
    });
    record.exit_code = ok ? 0 : kExitNumerical;
    if (writer) WriteFileAtomically(prefix + job.name + ".json", DumpJson(doc));
    for (const std::string& ext : extensions) {
      if (!writer || FileExists(prefix + job.name + ext)) record.files.emplace_back(ext.substr(1), job.name + ext);
    }
    record.result_status = StringField(doc, "status");
    record.message = StringField(doc, "message");
    if (ok) {
      record.status = "ok";
    } else {
      record.status = "failed";
      status = "failed";
    }
    write_summary("running");
  }
  outcome.status = status;
  outcome.summary = StudySummaryJson(s, dir, records, status);
  if (writer) WriteFileAtomically(prefix + "summary.json", DumpJson(outcome.summary));
  return outcome;
}

}  // namespace hybridgait
