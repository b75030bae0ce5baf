// The study report, DIR/index.html (hybridgait/pictures/report.h), written after a study's last
// job (hybridgait/study/study_folder.h): the study's settings, the jobs with their status and key
// numbers, each continue job's branch plot inline, and an animation (animated SVG) of each limit
// cycle found.
#pragma once

#include <string>

#include "hybridgait/core/registry.h"
#include "hybridgait/sim/simulator_options.h"
#include "hybridgait/study/study.h"
#include "hybridgait/study/study_run.h"

namespace hybridgait {

// Writes dir/index.html atomically from RunStudy's `outcome` of `study`: each job's status,
// message and files from its record, its numbers and pictures from its typed result (the same
// renderers made its files; nothing is read back from `dir`). The study's model and its drawing
// come from `models`; animations use the study's simulator options.
void WriteStudyReport(const Study& study, const std::string& dir, const StudyOutcome& outcome,
                      const SimulatorOptions& simulator, const ModelRegistry& models);

}  // namespace hybridgait
