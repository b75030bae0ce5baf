// hybridgait study FILE.toml [--out DIR] [--json]
//
// Runs the jobs of a study file (format: hybridgait/io/study.h) in order through the same code as
// `simulate`, `find-cycle`, `continue` and `optimize` (commands.h), and writes into DIR, per job,
// the files the subcommand writes (NAME.json, its --json document; NAME.csv; NAME.svg),
// summary.json and the report index.html. The study's values reach the subcommands typed, as
// the study reader checked them against the option schema; the subcommands check them again.
//
// Bad input anywhere in the study exits 2 before any job runs or any file is written: the file is
// parsed and checked against the model, then every job's options go through the subcommand's own
// checks (RunControl::check_only). A job that ends in a numerical failure is recorded with its
// status, the rest still run (a job that starts from it is skipped), and the study exits 3.
#include <unistd.h>  // access: can this run create DIR in its parent

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>

#include "builtin_models.h"
#include "commands.h"
#include "common.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/core/log.h"
#include "hybridgait/io/atomic_file.h"
#include "hybridgait/io/study.h"
#include "study_grid.h"
#include "study_mpi.h"
#include "study_report.h"

namespace hybridgait::cli::cmd_study {
namespace {


// The subcommand options of one job; only the member of the job's kind is used.
struct JobOptions {
  cmd_simulate::Options simulate;
  cmd_find_cycle::Options find_cycle;
  cmd_continue::Options continue_;
  cmd_optimize::Options optimize;
};

bool IsGrid(const StudyJob& job) {
  return job.kind == StudyJobKind::kSweep || job.kind == StudyJobKind::kBasin ||
         job.kind == StudyJobKind::kOrbitDiagram;
}

// Where a job starts when it names an earlier one: that job's end state (or branch point) and the
// parameters it ran with.
struct JobStart {
  StateValues state;       // every continuous and discrete state
  StateValues parameters;  // (name, value) as assignments: the study's [set] and the job's own
};

// The study's model inputs (job == nullptr), or a job's: its own [set] and [init] in place of
// the study's, or, from a start, the start's state exactly and its parameters with the job's own
// [set] on top.
ModelInputOptions StudyModelInputs(const Study& s, const StudyJob* job, const JobStart* start) {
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

IntegratorFlags ToFlags(const StudyIntegrator& i) {
  IntegratorFlags f;
  f.rtol = i.rtol;
  f.atol = i.atol;
  f.t_max = i.t_max;
  f.method = i.method;
  return f;
}

// Output paths are `path_prefix` + the job's name + extension, in the check pass too (where the
// subcommands check everything but the paths, as DIR may not exist yet).
JobOptions MakeJobOptions(const Study& s, const StudyJob& job,
                          const JobStart* start, const std::string& path_prefix) {
  JobOptions o;
  const ModelInputOptions model = StudyModelInputs(s, &job, start);
  const IntegratorFlags integrator = ToFlags(JobIntegrator(s, job));
  const std::string base = path_prefix + job.name;
  switch (job.kind) {
    case StudyJobKind::kSimulate: {
      cmd_simulate::Options& x = o.simulate;
      x.model = model;
      x.integrator = integrator;
      x.strides = job.strides;
      x.max_events = job.max_events;
      x.output_interval = job.output_interval;
      x.out = base + ".csv";
      break;
    }
    case StudyJobKind::kFindCycle: {
      cmd_find_cycle::Options& x = o.find_cycle;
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
      cmd_continue::Options& x = o.continue_;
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
      cmd_optimize::Options& x = o.optimize;
      x.model = model;
      x.integrator = integrator;
      if (!job.objective.empty()) x.objective = job.objective;
      x.vary = job.vary;
      for (const StudyJob::Bounds& b : job.bounds) x.bounds.push_back({b.name, b.lower, b.upper});
      if (!job.algorithm.empty()) x.algorithm = job.algorithm;
      x.max_evals = job.max_evals;
      if (!job.floquet.empty()) x.floquet = job.floquet;
      x.quiet = true;  // a study logs one line per job, not per evaluation
      break;
    }
    case StudyJobKind::kSweep:
    case StudyJobKind::kBasin:
    case StudyJobKind::kOrbitDiagram:
      break;  // run by study_grid.cc, not by a subcommand
  }
  return o;
}

int RunJob(const StudyJob& job, const JobOptions& o, const RunControl& control) {
  switch (job.kind) {
    case StudyJobKind::kSimulate: return cmd_simulate::Run(o.simulate, control);
    case StudyJobKind::kFindCycle: return cmd_find_cycle::Run(o.find_cycle, control);
    case StudyJobKind::kContinue: return cmd_continue::Run(o.continue_, control);
    case StudyJobKind::kOptimize: return cmd_optimize::Run(o.optimize, control);
    case StudyJobKind::kSweep:
    case StudyJobKind::kBasin:
    case StudyJobKind::kOrbitDiagram:
      break;
  }
  return kExitInternalError;
}

// Bad input found by a subcommand's own checks, prefixed with where the job is in the file.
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

// The state a successful simulate or find_cycle job ends in; empty if it has none.
StateValues EndState(const StudyJob& job, const Json& doc) {
  const char* y = job.kind == StudyJobKind::kSimulate ? "final_state" : "state";
  const char* z = job.kind == StudyJobKind::kSimulate ? "final_discrete_state" : "discrete_state";
  StateValues init;
  for (const char* key : {y, z}) {
    if (!doc.contains(key) || !doc[key].is_object()) continue;
    for (const auto& [name, value] : doc[key].items()) {
      if (!value.is_number()) return {};  // non-finite: no state to start from
      init.emplace_back(name, value.get<double>());
    }
  }
  return init;
}

// A successful continue job, for the jobs that start from one of its points.
struct BranchStart {
  std::string param;       // the branch parameter
  Json points;             // its document's points: value, state, ...
  StateValues parameters;  // what the job ran with
  StateValues discrete;    // the discrete state of every point
};

// The start at the branch point `job` chooses (start_point or start_near); empty, or why there
// is no such point (a numerical outcome: the branch is known only once it has run).
std::string BranchPoint(const BranchStart& b, const StudyJob& job, JobStart* start) {
  const long n = static_cast<long>(b.points.size());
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
      const Json& v = b.points[static_cast<size_t>(i)]["value"];
      if (!v.is_number()) continue;
      const double d = std::abs(v.get<double>() - *job.start_near);
      if (k < 0 || d < best) {
        k = i;
        best = d;
      }
    }
    if (k < 0) return "branch '" + job.start + "' has no point with a finite " + b.param;
  }
  const Json& q = b.points[static_cast<size_t>(k)];
  start->state.clear();
  if (q.contains("state") && q["state"].is_object()) {
    for (const auto& [name, value] : q["state"].items()) {
      if (!value.is_number()) {  // non-finite: no state to start from
        start->state.clear();
        break;
      }
      start->state.emplace_back(name, value.get<double>());
    }
  }
  if (start->state.empty() || !q["value"].is_number()) {
    return "point " + std::to_string(k) + " of branch '" + job.start + "' has no finite state";
  }
  for (const auto& z : b.discrete) start->state.push_back(z);
  start->parameters = MergeValues(b.parameters, {{b.param, q["value"].get<double>()}});
  return "";
}

// Checks that `dir` is, or can be made, a writable directory (its parent exists and is writable);
// throws InvalidArgument otherwise. Nothing is created.
void CheckDirectory(const std::string& dir) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(dir, ec);
  if (std::filesystem::exists(st)) {
    Require(std::filesystem::is_directory(st), "cannot write the study's results to '" + dir +
                                                   "': it exists and is not a directory; give "
                                                   "another --out");
    CheckWritablePath(dir + "/summary.json");
    return;
  }
  std::string name = dir;  // "res/" is the folder res in the working directory
  while (name.size() > 1 && name.back() == '/') name.pop_back();
  const std::string parent = std::filesystem::path(name).parent_path().string();
  const std::string p = parent.empty() ? "." : parent;
  const std::filesystem::file_status ps = std::filesystem::status(p, ec);
  Require(std::filesystem::is_directory(ps),
          "cannot create the output directory '" + dir + "': '" + p +
              "' is not an existing directory; create it or give another --out");
  Require(::access(p.c_str(), W_OK | X_OK) == 0,
          "cannot create the output directory '" + dir + "': '" + p +
              "' is not writable; give another --out");
}

// Makes `dir` unless it is a directory already; true if it was made.
bool PrepareDirectory(const std::string& dir) {
  CheckDirectory(dir);
  std::error_code ec;
  const bool made = std::filesystem::create_directory(dir, ec);
  if (ec) {
    throw InvalidArgument("cannot create the output directory '" + dir + "': " + ec.message() +
                          "; create its parent directory or give another --out");
  }
  return made;
}

// The files a job writes into DIR, as extensions of its name.
std::vector<std::string> OutputExtensions(const StudyJob& job) {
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

bool FileExists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

// Removes `path` if it is there (an earlier run's file); a failure shows when it is written.
void RemoveStale(const std::string& path) {
  std::error_code ec;
  std::filesystem::remove(path, ec);
}

struct JobRecord {
  std::string status = "pending";  // ok | failed | skipped
  int exit_code = 0;
  std::string result_status;  // the job document's own status
  std::string message;
  std::vector<std::pair<std::string, std::string>> files;  // (kind, file name in DIR)
};

Json SummaryJson(const Study& s, const std::string& dir, const std::vector<JobRecord>& records,
                 const std::string& status) {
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
    const JobRecord& r = records[k];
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

void PrintTable(const Study& s, const std::string& dir, const std::vector<JobRecord>& records,
                const std::string& status) {
  std::cout << "study " << s.name << " (model " << s.model << "): " << s.jobs.size() << " job"
            << (s.jobs.size() == 1 ? "" : "s") << ", status " << status << ", results in " << dir
            << "\n";
  std::vector<std::vector<std::string>> rows{{"#", "job", "kind", "status", "result", "files"}};
  for (size_t k = 0; k < s.jobs.size(); ++k) {
    std::string files;
    for (const auto& [kind, name] : records[k].files) files += (files.empty() ? "" : ", ") + name;
    rows.push_back({std::to_string(k), s.jobs[k].name, ToString(s.jobs[k].kind),
                    records[k].status, records[k].result_status, files});
  }
  std::cout << FormatTable(rows, 2);
  for (size_t k = 0; k < s.jobs.size(); ++k) {
    if (records[k].status != "ok" && !records[k].message.empty()) {
      std::cout << "job " << s.jobs[k].name << ": " << records[k].message << "\n";
    }
  }
}

int RunJobs(const Options& o, const Study& s, const std::string& dir,
            std::vector<std::string>* written, Json* document);

}  // namespace

// With control.check_only: every check, then kExitSuccess before anything is made or run.
int Run(const Options& o, const RunControl& control) {
  StartMpi();  // under mpirun: this process is one rank of the study
  const Study s = ReadStudyFile(o.file, &BuiltinModels());
  const std::string dir = o.out.empty() ? "study-" + s.name : o.out;

  // The model's values as the study sets them (parameter ranges included), then every job through
  // its subcommand's own checks, before anything is written. A job that starts
  // from an earlier one is checked with the study's [init] state in place of the one it will get
  // (the same names, so the same checks).
  try {
    ResolveModelInputs(StudyModelInputs(s, nullptr, nullptr));
  } catch (const UnknownName& e) {
    throw UnknownName(s.file + ": [set] / [init]: " + e.what());
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(s.file + ": [set] / [init]: " + e.what());
  }
  const std::string prefix = dir + "/";
  for (const StudyJob& job : s.jobs) {
    if (IsGrid(job)) {
      WithJobContext(job, [&] {
        CheckGridJob(job, ResolveModelInputs(StudyModelInputs(s, &job, nullptr)),
                     ResolveIntegratorFlags(ToFlags(JobIntegrator(s, job)), SimulatorOptions{}));
        return 0;
      });
      continue;
    }
    const JobOptions options = MakeJobOptions(s, job, nullptr, prefix);
    RunControl check;
    check.check_only = true;
    check.check_paths = false;  // checked below, once DIR exists
    WithJobContext(job, [&] { return RunJob(job, options, check); });
  }
  if (o.threads) OptionValue(option::kThreads, o.threads, 0);
  if (control.check_only) {
    CheckDirectory(dir);
    return kExitSuccess;
  }
  const bool writer = MpiRank() == 0;
  const bool made = writer && PrepareDirectory(dir);
  // Exit 2 part-way (an output that cannot be written after all) leaves nothing of this run: its
  // files are removed, and DIR too if this run made it.
  std::vector<std::string> written;
  try {
    return RunJobs(o, s, dir, &written, control.document);
  } catch (...) {
    std::error_code ec;
    for (const std::string& f : written) std::filesystem::remove(f, ec);
    if (made) std::filesystem::remove(dir, ec);  // only if empty
    throw;
  }
}

namespace {

// Runs the jobs into `dir` (which exists); every file it may have written is added to `written`
// before it is written. The summary goes to *document if given, else to stdout. Under MPI every
// rank runs every job (the grid jobs split their points) and only rank 0 writes.
int RunJobs(const Options& o, const Study& s, const std::string& dir,
            std::vector<std::string>* written, Json* document) {
  const bool writer = MpiRank() == 0;
  std::vector<JobRecord> records(s.jobs.size());
  std::map<std::string, JobStart> end_states;  // job name -> its end state
  std::map<std::string, BranchStart> branches;  // continue job name -> its branch
  std::string status = "ok";
  const std::string prefix = dir + "/";
  auto write_summary = [&](const std::string& state) {
    if (writer) WriteFileAtomically(prefix + "summary.json", DumpJson(SummaryJson(s, dir, records, state)));
  };
  std::vector<std::string> checkpoints;  // removed when the study has run to its end
  if (writer) {
    // Every output path of every job, before the first job runs.
    CheckWritablePath(prefix + "summary.json");
    for (const StudyJob& job : s.jobs) {
      for (const std::string& ext : OutputExtensions(job)) CheckWritablePath(prefix + job.name + ext);
    }
    written->push_back(prefix + "summary.json");
    // An earlier run's report would describe that run; this run's report is removed with the rest
    // if the run fails part-way.
    written->push_back(prefix + "index.html");
    RemoveStale(prefix + "index.html");
  }
  for (size_t k = 0; k < s.jobs.size(); ++k) {
    const StudyJob& job = s.jobs[k];
    JobRecord& record = records[k];
    const std::vector<std::string> extensions = OutputExtensions(job);
    // Files of an earlier run in the same DIR would look like results of this one.
    if (writer) {
      for (const std::string& ext : extensions) {
        written->push_back(prefix + job.name + ext);
        RemoveStale(written->back());
      }
    }

    const JobStart* start = nullptr;
    JobStart point;  // a branch point's start
    if (!job.start.empty()) {
      const auto found = end_states.find(job.start);
      const auto branch = branches.find(job.start);
      std::string why;
      if (branch != branches.end()) {
        why = BranchPoint(branch->second, job, &point);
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
    if (IsGrid(job)) {
      GridRun run;
      run.threads = o.threads ? static_cast<int>(*o.threads) : 0;
      run.progress = !o.quiet;
      run.resume = o.resume;
      run.checkpoint = prefix + job.name + ".checkpoint";
      run.rank = MpiRank();
      run.ranks = MpiSize();
      checkpoints.push_back(run.checkpoint);
      const GridJobFiles files = WithJobContext(job, [&] {
        return RunGridJob(job, ResolveModelInputs(StudyModelInputs(s, &job, start)),
                          ResolveIntegratorFlags(ToFlags(JobIntegrator(s, job)), SimulatorOptions{}), run);
      });
      if (writer) {
        WriteFilesAtomically({{prefix + job.name + ".json", DumpJson(files.document)},
                              {prefix + job.name + ".csv", files.csv},
                              {prefix + job.name + ".svg", files.svg}});
      }
      for (const std::string& ext : extensions) record.files.emplace_back(ext.substr(1), job.name + ext);
      record.exit_code = kExitSuccess;
      record.status = "ok";
      record.result_status = "complete";
      write_summary("running");
      continue;
    }
    const JobOptions options = MakeJobOptions(s, job, start, prefix);
    Json doc;
    RunControl control;
    control.document = &doc;
    record.exit_code = WithJobContext(job, [&] { return RunJob(job, options, control); });
    if (writer) WriteFileAtomically(prefix + job.name + ".json", DumpJson(doc));
    for (const std::string& ext : extensions) {
      if (!writer || FileExists(prefix + job.name + ext)) record.files.emplace_back(ext.substr(1), job.name + ext);
    }
    record.result_status = doc.contains("status") && doc["status"].is_string()
                               ? doc["status"].get<std::string>()
                               : "";
    record.message = doc.contains("message") && doc["message"].is_string()
                         ? doc["message"].get<std::string>()
                         : "";
    if (record.exit_code == kExitSuccess) {
      record.status = "ok";
      const StateValues parameters = start != nullptr ? MergeValues(start->parameters, job.set)
                                                      : JobSet(s, job);
      if (job.kind == StudyJobKind::kSimulate || job.kind == StudyJobKind::kFindCycle) {
        StateValues end = EndState(job, doc);
        if (!end.empty()) end_states[job.name] = {std::move(end), parameters};
      }
      if (job.kind == StudyJobKind::kContinue && doc.contains("points") && doc["points"].is_array()) {
        // The branch's discrete state is the one its start had, at every point.
        const ModelInputs in = ResolveModelInputs(StudyModelInputs(s, &job, start));
        BranchStart b{job.param, doc["points"], parameters, {}};
        for (int i = 0; i < in.model->nz(); ++i) {
          b.discrete.emplace_back(in.model->discrete_states()[i].name, in.z0[i]);
        }
        branches[job.name] = std::move(b);
      }
    } else {
      record.status = "failed";
      status = "failed";
    }
    write_summary("running");
  }
  const Json summary = SummaryJson(s, dir, records, status);
  if (writer) {
    WriteFileAtomically(prefix + "summary.json", DumpJson(summary));
    WriteStudyReport(s, dir, summary, ResolveIntegratorFlags(ToFlags(s.integrator), SimulatorOptions{}));
    for (const std::string& c : checkpoints) RemoveStale(c);  // the files are final
  }
  if (!writer) {
    // Other ranks print nothing.
  } else if (document != nullptr) {
    *document = summary;
  } else if (o.json) {
    PrintJson(summary);
  } else {
    PrintTable(s, dir, records, status);
  }
  return status == "ok" ? kExitSuccess : kExitNumerical;
}

}  // namespace

void Register(CLI::App& parent, CommandList& commands) {
  auto o = std::make_shared<Options>();
  CLI::App* app = commands.Add(parent, "study",
                               "Run a study file (TOML): simulate, find_cycle, continue, "
                               "optimize, sweep, basin and orbit_diagram jobs in order, results "
                               "into a directory",
                               [o](const RunControl& c) { return Run(*o, c); });
  app->add_option("FILE", o->file, "Study file (.toml); format in the README")->required();
  app->add_option("--out", o->out,
                  "Directory for the results (default: study-NAME in the working directory, "
                  "NAME the study's name); created if missing")
      ->type_name("DIR");
  AddJsonFlag(app, &o->json);
  AddNumberOption(app, option::kThreads, &o->threads, "default: all cores");
  app->add_flag("-q,--quiet", o->quiet, "No progress lines on stderr");
  app->add_flag("--resume", o->resume,
                "Continue the grid jobs of a killed run from their checkpoints in DIR");
}

}  // namespace hybridgait::cli::cmd_study
