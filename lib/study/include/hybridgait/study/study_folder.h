// A study file run into its results folder, as `hybridgait study FILE --out DIR` and the Python
// module's study() run it: the study's plugins loaded, the file read and checked against the
// models, the folder checked (and made), every job run by the study runner
// (hybridgait/study/study_run.h) with the grid jobs' progress lines and checkpoints, then the
// report (index.html, hybridgait/study/study_report.h); a checkpoint of a finished grid job is
// removed. What is printed is the caller's.
//
// Bad input anywhere in the study throws InvalidArgument / UnknownName before any job runs or any
// file is written. An output that cannot be written part-way throws too and leaves nothing of
// this run: its files are removed, and the folder if this run made it.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hybridgait/core/registry.h"
#include "hybridgait/study/study.h"
#include "hybridgait/study/study_run.h"
#include "hybridgait/text/json.h"

namespace hybridgait {

struct StudyFolderOptions {
  std::string out;              // the results folder; empty: study-NAME in the working directory
  std::optional<long> threads;  // grid jobs' worker threads (option::kThreads); unset: all cores
  bool quiet = false;           // no grid progress lines on stderr
  bool resume = false;          // grid jobs continue from their checkpoints in the folder
  bool check_only = false;      // every check, then return before anything is made or run
  // The processes of the study (MPI, the command line's): this one and their number, and the
  // grid runner's exchange between them (GridJobRun). Default: one process.
  int rank = 0, ranks = 1;
  std::function<std::vector<Json>(const std::vector<Json>&)> broadcast;
  std::function<std::vector<std::string>(const std::vector<std::string>&)> gather;
  std::function<void(int to, const std::string& message)> send;
  std::function<std::string(int from)> receive;
};

struct StudyFolderResult {
  Study study;
  std::string dir;          // the results folder
  StudyOutcome outcome;     // empty with check_only
};

// Runs the study file `file` into its folder; the study's plugins are loaded into *models first,
// so that its model can be one of theirs. Rank 0 alone writes files.
StudyFolderResult RunStudyFolder(const std::string& file, ModelRegistry* models,
                                 const StudyFolderOptions& options);

}  // namespace hybridgait
