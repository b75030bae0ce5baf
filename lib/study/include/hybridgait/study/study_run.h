// The study runner: the jobs of a parsed Study (hybridgait/study/study.h) run in order in one
// process, as a library. Each simulate, find_cycle, continue and optimize job holds the job
// layer's description (hybridgait/jobs/jobs.h), is resolved (checked) once before anything runs
// (CheckStudy), completed with its start's state and parameters when it runs, and its typed
// result gives the start of the later jobs that name it (an end state, a periodic
// state, a branch point, an optimized gait with its parameters; nothing is read back from a
// document) and, kept in the outcome, the report's numbers and pictures. Grid jobs (sweep, basin, orbit_diagram) go to the grid runner
// (hybridgait/study/study_grid.h), through a callback where the caller adds progress lines and the
// exchange between processes. The runner writes, into the study's directory, each job's files
// (NAME.json, the subcommand's --json document; NAME.csv; NAME.svg) and summary.json, rewritten
// after every job; the directory itself, the report page and what is printed are the caller's.
//
// A job that ends in a numerical failure is recorded with its status and the rest still run; a job
// that starts from it is skipped. Bad input throws (InvalidArgument / UnknownName, prefixed with
// the job's place in the file) before any job runs, from CheckStudy.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "hybridgait/core/declare_name_table.h"
#include "hybridgait/jobs/jobs.h"
#include "hybridgait/sim/simulator_options.h"
#include "hybridgait/study/study.h"
#include "hybridgait/study/study_grid.h"
#include "hybridgait/text/json.h"

namespace hybridgait {

// Where a job starts when it names an earlier one: that job's end state exactly (every continuous
// and discrete state) and the parameters it ran with, as assignments (the study's [set] and the
// job's own; a branch point's parameter at its value; an optimize job's optimized values).
struct StudyJobStart {
  std::vector<std::pair<std::string, double>> state;
  std::vector<std::pair<std::string, double>> parameters;
};

// The study's model inputs (job == nullptr), or a job's: its own [set] and [init] in place of the
// study's, or, from a start, the start's state exactly (no section completion) and its parameters
// with the job's own [set] on top.
ModelInputOptions StudyModelInputs(const Study& study, const StudyJob* job,
                                   const StudyJobStart* start);
IntegratorFlags StudyIntegratorFlags(const StudyIntegrator& integrator);

// The files a job writes into the study's directory, as extensions of its name (".json", ...).
std::vector<std::string> StudyJobExtensions(const StudyJob& job);

bool IsGridJob(const StudyJob& job);

// A grid job as checked: its model inputs and integrator options (the grid runner's options are
// made from the job's description when it runs; CheckGridJob has checked them).
struct ResolvedGridJob {
  ModelInputs in;
  SimulatorOptions sim;
};

// A job as CheckStudy resolved it, the alternative of its kind: the job layer's resolved job
// (its output paths the job's file names, without the directory) or a grid job's inputs.
using ResolvedStudyJob =
    std::variant<ResolvedSimulateJob, ResolvedFindCycleJob, ResolvedContinueJob,
                 ResolvedOptimizeJob, ResolvedGridJob, ResolvedBifurcationsJob, ResolvedCurveJob,
                 ResolvedOptimalGaitsJob>;

struct CheckedStudy {
  std::vector<ResolvedStudyJob> jobs;  // one per job, in order
};

// Checks the whole study against `models` before anything is run or written, and resolves every
// job once: the study's [set], [init] and [integrator], then every job resolved by the job layer
// (or checked by the grid runner) from the study's [set] and [init] with its own (a job with a
// start: the study's [init] state in place of the start it will get, the same names, so the same
// checks; RunStudy completes it with the start). Output paths are not checked (the directory may
// not exist yet). Throws InvalidArgument / UnknownName prefixed with the file (and the job's
// place in it; a value out of range at its line).
CheckedStudy CheckStudy(const Study& study, const ModelRegistry& models);

// A grid job's inputs from a job's resolved model inputs (the model is in.model, not copied).
GridJobInputs GridInputs(const ModelInputs& in);

// How the grid jobs run: the caller's runner (progress, processes) for one job from its model
// inputs (for a basin, in.y0 is the cycle) with its checkpoint file; returns the job's result
// (hybridgait::RunGridJob's: complete where the files are written, a sweep's in every process,
// as later jobs may start from its points). RunStudy renders the files.
using StudyGridRunner = std::function<GridJobResult(
    const StudyJob& job, const ModelInputs& in, const SimulatorOptions& sim,
    const std::string& checkpoint)>;

struct StudyRunOptions {
  std::string dir;      // the results directory; it exists
  bool writer = true;   // this process writes the files (one of several processes: rank 0)
  // Unset: hybridgait::RunGridJob in this process (all cores, no progress, no resume).
  StudyGridRunner run_grid;
};

// A study job's outcome in the summary and the table: "pending", "ok", "failed", "skipped".
enum class StudyJobStatus { kPending, kOk, kFailed, kSkipped };
inline constexpr NamedValue<StudyJobStatus> kStudyJobStatusNames[] = {
    {StudyJobStatus::kPending, "pending"},
    {StudyJobStatus::kOk, "ok"},
    {StudyJobStatus::kFailed, "failed"},
    {StudyJobStatus::kSkipped, "skipped"},
};
HYBRIDGAIT_NAME_TABLE(StudyJobStatus, kStudyJobStatuses, "study job status", kStudyJobStatusNames);
// The study's: "running" (in the summary written after each job), "ok", "failed".
enum class StudyStatus { kRunning, kOk, kFailed };
inline constexpr NamedValue<StudyStatus> kStudyStatusNames[] = {
    {StudyStatus::kRunning, "running"},
    {StudyStatus::kOk, "ok"},
    {StudyStatus::kFailed, "failed"},
};
HYBRIDGAIT_NAME_TABLE(StudyStatus, kStudyStatuses, "study status", kStudyStatusNames);

struct StudyJobRecord {
  StudyJobStatus status = StudyJobStatus::kPending;
  int exit_code = 0;               // the command's: 0 success, 3 a numerical outcome
  std::string result_status;       // the job document's own status
  std::string message;
  std::vector<std::pair<std::string, std::string>> files;  // (kind, file name in the directory)
};

// A job's typed result as this run made it (the structs the results layer turns into the job's
// files), for the report: empty (monostate) for a job that was skipped.
using StudyJobResult =
    std::variant<std::monostate, SimulateJobResult, FindCycleJobResult, ContinueJobResult,
                 OptimizeJobResult, GridJobResult, BifurcationsJobResult, CurveJobResult,
                 OptimalGaitsJobResult>;

struct StudyOutcome {
  std::vector<StudyJobRecord> records;   // one per job, in order
  std::vector<StudyJobResult> results;   // one per job, in order
  StudyStatus status = StudyStatus::kOk;
  Json summary;                          // summary.json (StudySummaryJson)
  std::vector<std::string> checkpoints;  // grid jobs' checkpoint files (removable once final)
};

// Runs every job of `study` in order, as `checked` (CheckStudy's for this study) resolved them.
// Before a file is written its path is added to *written (so that a caller can remove this run's
// files if it throws part-way, e.g. on an output that cannot be written after all:
// InvalidArgument).
StudyOutcome RunStudy(const Study& study, CheckedStudy checked, const ModelRegistry& models,
                      const StudyRunOptions& options, std::vector<std::string>* written);
// The same, checked here first.
StudyOutcome RunStudy(const Study& study, const ModelRegistry& models,
                      const StudyRunOptions& options, std::vector<std::string>* written);

// summary.json: {"study", "file", "description", "model", "out", "status", "jobs": [{"name",
// "kind", "start", "status", "exit_code", "result_status", "files", "message"}]}.
Json StudySummaryJson(const Study& study, const std::string& dir,
                      const std::vector<StudyJobRecord>& records, StudyStatus status);

}  // namespace hybridgait
