// The progress line of a grid job (sweep, basin, orbit_diagram; hybridgait/study/study_grid.h) on
// stderr: points done, rate and time left, once the job has run a second; a bar redrawn in place
// on a terminal, a plain line every few seconds otherwise. Give Done to GridJobRun::progress.
#pragma once

#include <chrono>
#include <string>

namespace hybridgait {

class GridProgressLine {
 public:
  // `label` starts the line (the job's name); disabled, Done prints nothing.
  GridProgressLine(std::string label, bool enabled);
  ~GridProgressLine();  // ends the redrawn bar's line
  GridProgressLine(const GridProgressLine&) = delete;
  GridProgressLine& operator=(const GridProgressLine&) = delete;

  // This process' points done so far out of `total` (GridJobRun::progress, under the scan layer's
  // lock).
  void Done(long done, long total);

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  long total_ = 0;
  bool enabled_, tty_, shown_ = false;
  Clock::time_point start_, last_;
};

}  // namespace hybridgait
