// The study report, DIR/index.html (hybridgait/pictures/report.h), written by `hybridgait study` after
// its last job: the study's settings, the jobs with their status and key numbers, each continue
// job's branch plot inline, and an animation (animated SVG) of each limit cycle found.
#pragma once

#include <string>

#include "common.h"
#include "hybridgait/sim/simulator.h"
#include "hybridgait/study/study.h"

namespace hybridgait::cli {

// Reads the jobs' documents and plots from `dir` as `summary` (the summary.json document) lists
// them and writes dir/index.html atomically. Animations use the study's simulator options.
void WriteStudyReport(const Study& study, const std::string& dir, const Json& summary,
                      const SimulatorOptions& simulator);

}  // namespace hybridgait::cli
