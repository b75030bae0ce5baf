// The study's grid jobs: the library's runner (hybridgait/study/study_grid.h) with this process'
// progress line on stderr, the MPI exchange and the resume tests' kill hook.
#include "study_grid.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "hybridgait/study/study_grid.h"
#include "hybridgait/study/study_run.h"
#include "study_mpi.h"

namespace hybridgait::cli {
namespace {

// ------------------------------------------------------------------ progress on stderr

// Points done, rate and time left, once the job has run a second: a bar redrawn in place on a
// terminal, a plain line every few seconds otherwise. Called under the scan layer's lock.
class Progress {
 public:
  Progress(std::string label, bool enabled)
      : label_(std::move(label)), enabled_(enabled), tty_(::isatty(STDERR_FILENO) == 1),
        start_(Clock::now()), last_(start_) {}
  ~Progress() {
    if (shown_ && tty_) std::fputc('\n', stderr);
  }
  void Done(long done, long total) {
    if (!enabled_ || total <= 0) return;
    total_ = total;
    const Clock::time_point now = Clock::now();
    const double elapsed = Seconds(now - start_);
    const double since = Seconds(now - last_);
    if (elapsed < 1.0 || (done < total_ && since < (tty_ ? 0.2 : 5.0))) return;
    last_ = now;
    shown_ = true;
    const double rate = done / elapsed;
    const double left = rate > 0 ? (total_ - done) / rate : 0;
    char tail[160];
    std::snprintf(tail, sizeof tail, "%ld/%ld points, %.3g/s, %s left", done, total_, rate,
                  Duration(left).c_str());
    if (tty_) {
      const int width = 30;
      const int full = static_cast<int>(width * done / total_);
      std::string bar(static_cast<size_t>(full), '#');
      bar += std::string(static_cast<size_t>(width - full), '-');
      std::fprintf(stderr, "\r%s [%s] %s ", label_.c_str(), bar.c_str(), tail);
    } else {
      std::fprintf(stderr, "%s: %s\n", label_.c_str(), tail);
    }
    std::fflush(stderr);
  }

 private:
  using Clock = std::chrono::steady_clock;
  static double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
  static std::string Duration(double s) {
    char b[32];
    if (s < 90) {
      std::snprintf(b, sizeof b, "%.0f s", s);
    } else if (s < 5400) {
      std::snprintf(b, sizeof b, "%.0f min", s / 60);
    } else {
      std::snprintf(b, sizeof b, "%.1f h", s / 3600);
    }
    return b;
  }
  std::string label_;
  long total_ = 0;
  bool enabled_, tty_, shown_ = false;
  Clock::time_point start_, last_;
};

// Test hook: HYBRIDGAIT_TEST_KILL_AFTER_POINTS=K ends the process abruptly (as a kill would) once
// K points are in the checkpoint; the resume tests use it. Unset: never.
long KillAfter() {
  const char* v = std::getenv("HYBRIDGAIT_TEST_KILL_AFTER_POINTS");
  return v != nullptr ? std::atol(v) : 0;
}

}  // namespace

void CheckGridJob(const StudyJob& job, const ModelInputs& in, const SimulatorOptions& sim) {
  hybridgait::CheckGridJob(job, GridInputs(in), sim);
}

GridJobResult RunGridJob(const StudyJob& job, const ModelInputs& in, const SimulatorOptions& sim,
                       const GridRun& run) {
  GridJobRun r;
  r.threads = run.threads;
  r.resume = run.resume;
  r.checkpoint = run.checkpoint;
  r.rank = run.rank;
  r.ranks = run.ranks;
  Progress progress(job.name, run.progress && run.rank == 0);
  const long kill_after = KillAfter();
  const bool keeps_checkpoint = run.rank == 0;
  r.progress = [&](long done, long total) {
    progress.Done(done, total);
    if (kill_after > 0 && done >= kill_after && keeps_checkpoint) std::_Exit(137);
  };
  r.broadcast = BroadcastRecords;
  r.gather = GatherRecords;
  if (run.ranks > 1) {
    r.send = SendText;
    r.receive = ReceiveText;
  }
  return hybridgait::RunGridJob(job, GridInputs(in), sim, r);
}

}  // namespace hybridgait::cli
