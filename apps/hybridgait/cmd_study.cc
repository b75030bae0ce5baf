// hybridgait study FILE.toml [--out DIR] [--json] [--threads N] [--quiet] [--resume]
//
// The command-line shell around the library's study runner (hybridgait/study/study_run.h), which
// runs the jobs of a study file (format: hybridgait/study/study.h) in order through the job layer
// that `simulate`, `find-cycle`, `continue` and `optimize` use (hybridgait/jobs/jobs.h), and writes
// into DIR, per job, the files the subcommand writes (NAME.json, its --json document; NAME.csv;
// NAME.svg) and summary.json, through the study layer's folder runner
// (hybridgait/study/study_folder.h: the folder's checks, the grid jobs' progress lines, the report
// index.html). Here: the flags, the MPI exchange (study_mpi.h) and the table.
//
// Bad input anywhere in the study exits 2 before any job runs or any file is written: the file is
// parsed and checked against the model, then every job is resolved by the job layer
// (CheckStudy). A job that ends in a numerical failure is recorded with its status, the rest still
// run (a job that starts from it is skipped), and the study exits 3.
#include <iostream>

#include "builtin_models.h"
#include "commands.h"
#include "common.h"
#include "hybridgait/scan/parallel.h"  // option::kThreads
#include "hybridgait/study/study.h"
#include "hybridgait/study/study_folder.h"
#include "hybridgait/study/study_run.h"
#include "study_mpi.h"

namespace hybridgait::cli::cmd_study {
namespace {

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
  StudyFolderOptions f;
  f.out = o.out;
  f.threads = o.threads;
  f.quiet = o.quiet;
  f.resume = o.resume;
  f.check_only = control.check_only;
  f.rank = MpiRank();
  f.ranks = MpiSize();
  f.broadcast = BroadcastRecords;
  f.gather = GatherRecords;
  f.send = SendText;
  f.receive = ReceiveText;
  const StudyFolderResult r = RunStudyFolder(o.file, &Models(), f);
  if (control.check_only) return kExitSuccess;
  if (f.rank != 0) {
    // Other ranks print nothing.
  } else if (control.document != nullptr) {
    *control.document = r.outcome.summary;
  } else if (o.json) {
    PrintJson(r.outcome.summary);
  } else {
    PrintTable(r.study, r.dir, r.outcome.records, r.outcome.status);
  }
  return r.outcome.status == StudyStatus::kOk ? kExitSuccess : kExitNumerical;
}

void Register(CLI::App& parent, CommandList& commands) {
  const auto [app, o] = commands.Add(parent, "study",
                                     "Run a study file (TOML): simulate, find_cycle, continue, "
                                     "optimize, sweep, basin and orbit_diagram jobs in order, "
                                     "results into a directory",
                                     Run);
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
