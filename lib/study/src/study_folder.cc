#include "hybridgait/study/study_folder.h"

#include <unistd.h>  // access: can this run create DIR in its parent

#include <cstdlib>
#include <filesystem>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/plugin_loader.h"
#include "hybridgait/jobs/model_inputs.h"
#include "hybridgait/scan/parallel.h"  // option::kThreads
#include "hybridgait/study/grid_progress.h"
#include "hybridgait/study/study_grid.h"
#include "hybridgait/study/study_report.h"
#include "hybridgait/text/atomic_file.h"

namespace hybridgait {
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

}  // namespace

StudyFolderResult RunStudyFolder(const std::string& file, ModelRegistry* models,
                                 const StudyFolderOptions& o) {
  // The study's plugins first (read without the model checks), so that its model can be one of
  // theirs.
  for (const StudyPlugin& plugin : ReadStudyFile(file).plugins) {
    LoadPlugin(plugin.path, models, plugin.where);
  }
  StudyFolderResult result;
  result.study = ReadStudyFile(file, models);
  const Study& s = result.study;
  result.dir = o.out.empty() ? "study-" + s.name : o.out;
  const std::string& dir = result.dir;
  CheckedStudy checked = CheckStudy(s, *models);
  if (o.threads) OptionValue(option::kThreads, o.threads, 0);
  if (o.check_only) {
    CheckDirectory(dir);
    return result;
  }
  const bool writer = o.rank == 0;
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
    g.rank = o.rank;
    g.ranks = o.ranks;
    GridProgressLine progress(job.name, !o.quiet && g.rank == 0);
    const long kill_after = KillAfter();
    const bool keeps_checkpoint = g.rank == 0;
    g.progress = [&progress, kill_after, keeps_checkpoint](long done, long total) {
      progress.Done(done, total);
      if (kill_after > 0 && done >= kill_after && keeps_checkpoint) std::_Exit(137);
    };
    g.broadcast = o.broadcast;
    g.gather = o.gather;
    if (g.ranks > 1) {
      g.send = o.send;
      g.receive = o.receive;
    }
    return RunGridJob(job, GridInputs(in), sim, g);
  };
  std::vector<std::string> written;
  try {
    result.outcome = RunStudy(s, std::move(checked), *models, run, &written);
    if (writer) {
      const SimulatorOptions simulator =
          ResolveIntegratorFlags(StudyIntegratorFlags(s.integrator), SimulatorOptions{});
      WriteStudyReport(s, dir, result.outcome, simulator, *models);
      std::error_code ec;  // the files are final; a checkpoint left behind is harmless
      for (const std::string& c : result.outcome.checkpoints) std::filesystem::remove(c, ec);
    }
    return result;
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

}  // namespace hybridgait
