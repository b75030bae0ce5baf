// The study report, DIR/index.html (hybridgait/pictures/report.h), written after a study's last
// job (hybridgait/study/study_folder.h): the study's settings, the jobs with their status and key
// numbers, each continue job's branch plot inline, and an animation (animated SVG) of each limit
// cycle found.
#pragma once

#include <string>

#include "hybridgait/core/registry.h"
#include "hybridgait/sim/simulator_options.h"
#include "hybridgait/study/study.h"
#include "hybridgait/text/json.h"

namespace hybridgait {

// Reads the jobs' documents and plots from `dir` as `summary` (the summary.json document) lists
// them and writes dir/index.html atomically. The study's model and its drawing come from
// `models`; animations use the study's simulator options.
void WriteStudyReport(const Study& study, const std::string& dir, const Json& summary,
                      const SimulatorOptions& simulator, const ModelRegistry& models);

}  // namespace hybridgait
