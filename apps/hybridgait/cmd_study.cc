// hybridgait study FILE.toml [--out DIR] [--json] [--threads N] [--quiet] [--resume]
//
// The command-line shell around the library's study runner (hybridgait/study/study_run.h), which
// runs the jobs of a study file (format: hybridgait/study/study.h) in order through the job layer
// that `simulate`, `find-cycle`, `continue` and `optimize` use (hybridgait/jobs/jobs.h), and writes
// into DIR, per job, the files the subcommand writes (NAME.json, its --json document; NAME.csv;
// NAME.svg) and summary.json. Here: the flags, the directory's checks, the grid jobs' progress
// line and MPI exchange (GridProgressLine, study_mpi.h) given to the study layer's grid runner, the report index.html, the table.
//
// Bad input anywhere in the study exits 2 before any job runs or any file is written: the file is
// parsed and checked against the model, then every job is resolved by the job layer
// (CheckStudy). A job that ends in a numerical failure is recorded with its status, the rest still
// run (a job that starts from it is skipped), and the study exits 3.
#include <unistd.h>  // access: can this run create DIR in its parent

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "builtin_models.h"
#include "hybridgait/core/plugin_loader.h"
#include "commands.h"
#include "common.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/core/log.h"
#include "hybridgait/scan/parallel.h"  // option::kThreads
#include "hybridgait/study/grid_progress.h"
#include "hybridgait/study/study.h"
#include "hybridgait/study/study_run.h"
#include "hybridgait/text/atomic_file.h"
#include "study_mpi.h"
#include "study_report.h"

namespace hybridgait::cli::cmd_study {
namespace {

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

// Test hook: HYBRIDGAIT_TEST_KILL_AFTER_POINTS=K ends the process abruptly (as a kill would) once
// K points are in a grid job's checkpoint; the resume tests use it. Unset: never.
long KillAfter() {
  const char* v = std::getenv("HYBRIDGAIT_TEST_KILL_AFTER_POINTS");
  return v != nullptr ? std::atol(v) : 0;
}

void PrintTable(const Study& s, const std::string& dir, const std::vector<StudyJobRecord>& records,
                StudyStatus status) {
  std::cout << "study " << s.name << " (model " << s.model << "): " << s.jobs.size() << " job"
            << (s.jobs.size() == 1 ? "" : "s") << ", status " << ToString(status) << ", results in " << dir
            << "\n";
  std::vector<std::vector<std::string>> rows{{"#", "job", "kind", "status", "result", "files"}};
  for (size_t k = 0; k < s.jobs.size(); ++k) {
    std::string files;
    for (const auto& [kind, name] : records[k].files) files += (files.empty() ? "" : ", ") + name;
    rows.push_back({std::to_string(k), s.jobs[k].name, ToString(s.jobs[k].kind),
                    ToString(records[k].status), records[k].result_status, files});
  }
  std::cout << FormatTable(rows, 2);
  for (size_t k = 0; k < s.jobs.size(); ++k) {
    if (records[k].status != StudyJobStatus::kOk && !records[k].message.empty()) {
      std::cout << "job " << s.jobs[k].name << ": " << records[k].message << "\n";
    }
  }
}

}  // namespace

// With control.check_only: every check, then kExitSuccess before anything is made or run.
int Run(const Options& o, const RunControl& control) {
  StartMpi();  // under mpirun: this process is one rank of the study
  // The study's plugins first (read without the model checks), so that its model can be one of
  // theirs.
  for (const StudyPlugin& plugin : ReadStudyFile(o.file).plugins) {
    LoadPlugin(plugin.path, &Models(), plugin.where);
  }
  const Study s = ReadStudyFile(o.file, &Models());
  const std::string dir = o.out.empty() ? "study-" + s.name : o.out;
  CheckedStudy checked = CheckStudy(s, Models());
  if (o.threads) OptionValue(option::kThreads, o.threads, 0);
  if (control.check_only) {
    CheckDirectory(dir);
    return kExitSuccess;
  }
  const bool writer = MpiRank() == 0;
  if (o.resume && writer) {
    // A checkpoint that cannot be read is refused before any job runs or an earlier file goes.
    for (const StudyJob& job : s.jobs) {
      if (IsGridJob(job)) CheckGridCheckpoint(GridCheckpointPath(dir, job), job, s.model);
    }
  }
  const bool made = writer && PrepareDirectory(dir);
  if (made) OutputTransaction::NoteNewDirectory(dir);
  StudyRunOptions run;
  run.dir = dir;
  run.writer = writer;
  run.run_grid = [&o](const StudyJob& job, const ModelInputs& in, const SimulatorOptions& sim,
                      const std::string& checkpoint) {
    GridJobRun g;
    g.threads = o.threads ? static_cast<int>(*o.threads) : 0;
    g.resume = o.resume;
    g.checkpoint = checkpoint;
    g.rank = MpiRank();
    g.ranks = MpiSize();
    GridProgressLine progress(job.name, !o.quiet && g.rank == 0);
    const long kill_after = KillAfter();
    const bool keeps_checkpoint = g.rank == 0;
    g.progress = [&progress, kill_after, keeps_checkpoint](long done, long total) {
      progress.Done(done, total);
      if (kill_after > 0 && done >= kill_after && keeps_checkpoint) std::_Exit(137);
    };
    g.broadcast = BroadcastRecords;
    g.gather = GatherRecords;
    if (g.ranks > 1) {
      g.send = SendText;
      g.receive = ReceiveText;
    }
    return RunGridJob(job, GridInputs(in), sim, g);
  };
  // Exit 2 part-way (an output that cannot be written after all) leaves nothing of this run: its
  // files are removed, and DIR too if this run made it.
  std::vector<std::string> written;
  try {
    const StudyOutcome outcome = RunStudy(s, std::move(checked), Models(), run, &written);
    if (writer) {
      WriteStudyReport(s, dir, outcome.summary,
                       ResolveIntegratorFlags(StudyIntegratorFlags(s.integrator), SimulatorOptions{}));
      std::error_code ec;  // the files are final; a checkpoint left behind is harmless
      for (const std::string& c : outcome.checkpoints) std::filesystem::remove(c, ec);
    }
    if (!writer) {
      // Other ranks print nothing.
    } else if (control.document != nullptr) {
      *control.document = outcome.summary;
    } else if (o.json) {
      PrintJson(outcome.summary);
    } else {
      PrintTable(s, dir, outcome.records, outcome.status);
    }
    return outcome.status == StudyStatus::kOk ? kExitSuccess : kExitNumerical;
  } catch (...) {
    std::error_code ec;
    for (const std::string& f : written) {
      // Only regular files: a symbolic link, FIFO or device named as an output stays.
      if (std::filesystem::symlink_status(f, ec).type() == std::filesystem::file_type::regular) {
        std::filesystem::remove(f, ec);
      }
    }
    if (made) std::filesystem::remove(dir, ec);  // only if empty
    throw;
  }
}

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
