// The study's grid jobs (sweep, basin, orbit_diagram): the study's typed values turned into the
// scan layer's options (checked once, before any job runs), the run itself in lib/scan with its
// progress on stderr and its checkpoint next to the outputs, and the result files rendered by
// lib/io (hybridgait/io/scan_output.h).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "common.h"
#include "hybridgait/io/json.h"
#include "hybridgait/io/study.h"

namespace hybridgait::cli {

// A job's end state: (name, value) of every continuous and discrete state.
using StateValues = std::vector<std::pair<std::string, double>>;

struct GridRun {
  int threads = 0;         // 0: all cores
  bool progress = true;    // progress on stderr for a job that runs over a second
  bool resume = false;     // continue from the checkpoint if there is one
  std::string checkpoint;  // the checkpoint file (DIR/NAME.checkpoint)
  int rank = 0, ranks = 1;  // MPI: this process and the number of processes (1: no MPI)
};

struct GridOutputs {
  Json document;  // NAME.json
  std::string csv, svg;
};

// Throws InvalidArgument (naming the job's place in the file and the fix) if the job's options,
// with the model inputs `in`, are not valid for the scan layer. Runs nothing.
void CheckGridJob(const StudyJob& job, const ModelInputs& in, const SimulatorOptions& sim);

// Runs the job from the model inputs `in` (for a basin: `in.y0` is the cycle) and renders its
// files. Every process of an MPI run calls it; the documents are complete on rank 0 only.
GridOutputs RunGridJob(const StudyJob& job, const ModelInputs& in, const SimulatorOptions& sim,
                       const GridRun& run);

}  // namespace hybridgait::cli
