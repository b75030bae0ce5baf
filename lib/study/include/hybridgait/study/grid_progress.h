// The study's grid jobs (sweep, basin, orbit_diagram) for `hybridgait study`: the library's
// runner (hybridgait/study/study_grid.h: options, checkpoint and resume, the split over ranks, the
// result files) with this process' progress line on stderr and the MPI exchange (study_mpi.h).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "common.h"
#include "hybridgait/text/json.h"
#include "hybridgait/study/study.h"
#include "hybridgait/study/study_grid.h"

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

// Throws InvalidArgument (naming the job's place in the file and the fix) if the job's options,
// with the model inputs `in`, are not valid for the scan layer. Runs nothing.
void CheckGridJob(const StudyJob& job, const ModelInputs& in, const SimulatorOptions& sim);

// Runs the job from the model inputs `in` (for a basin: `in.y0` is the cycle), with progress
// and the split over MPI ranks. Every process of an MPI run calls it; the result is complete in
// every process.
GridJobResult RunGridJob(const StudyJob& job, const ModelInputs& in, const SimulatorOptions& sim,
                        const GridRun& run);

}  // namespace hybridgait::cli
