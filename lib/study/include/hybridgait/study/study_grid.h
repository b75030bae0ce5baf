// The grid jobs of a study (sweep, basin, orbit_diagram; hybridgait/study/study.h), run as a
// library: the study's typed values turned into the scan layer's options (checked once, before
// any job runs), the run itself with its checkpoint (DIR/NAME.checkpoint: a header line naming the
// job's inputs, then one JSON record per finished point, appended as it finishes, so that a killed
// run resumes where it stopped), the split of the points over processes, and a result struct
// that RenderGridJob turns into the job's files (JSON, CSV, SVG). Progress, process start-up and
// the exchange between processes are the caller's, as callbacks in GridJobRun (the command line:
// GridProgressLine, grid_progress.h, and its MPI exchange), so that the library links no MPI.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/model.h"
#include "hybridgait/scan/basin.h"
#include "hybridgait/scan/orbit_diagram.h"
#include "hybridgait/scan/sweep.h"
#include "hybridgait/sim/simulator_options.h"
#include "hybridgait/study/study.h"
#include "hybridgait/text/json.h"

namespace hybridgait {

// What a grid job starts from: the model (not owned), its parameters and state (for a basin, y0
// is the cycle, on the section).
struct GridJobInputs {
  const HybridModel* model = nullptr;
  Eigen::VectorXd p, y0, z0;
};

// How the job runs in this process.
struct GridJobRun {
  int threads = 0;          // 0: all cores
  bool resume = false;      // continue from the checkpoint if there is one
  std::string checkpoint;   // the checkpoint file (kept by rank 0 only)
  int rank = 0, ranks = 1;  // this process and the number of processes (1: one process)
  // After every point this process finishes (under the scan layer's lock): its count so far and
  // this process' total for the job (points not already done). Optional.
  std::function<void(long done, long total)> progress;
  // With ranks > 1 (collective calls, every process): rank 0's checkpoint records on every
  // process; on rank 0 the record lines of every other process, elsewhere nothing.
  std::function<std::vector<Json>(const std::vector<Json>&)> broadcast;
  std::function<std::vector<std::string>(const std::vector<std::string>&)> gather;
  // With ranks > 1, point to point (a sweep's column start, handed from the rank that computed a
  // column point to the rank whose row the next one starts): send `message` to rank `to`, and
  // the next message from rank `from`. Called from worker threads, one at a time. Optional: if
  // either is empty, every rank computes a sweep's column itself.
  std::function<void(int to, const std::string& message)> send;
  std::function<std::string(int from)> receive;
};

// The result of one grid job; only the member of `kind` is filled (complete on rank 0).
struct GridJobResult {
  StudyJobKind kind = StudyJobKind::kSweep;
  SweepResult sweep;
  BasinResult basin;
  Eigen::VectorXd cycle;  // basin: the cycle's state
  OrbitDiagramResult orbit_diagram;
};

struct GridJobFiles {
  Json document;  // NAME.json
  std::string csv, svg;
};

// Throws InvalidArgument / UnknownName (naming the problem and the fix) if the job's options, with
// the inputs `in`, are not valid for the scan layer. Runs nothing.
void CheckGridJob(const StudyJob& job, const GridJobInputs& in, const SimulatorOptions& sim);

// DIR/NAME.checkpoint, the checkpoint file of grid job `job` of a study run into `dir`.
std::string GridCheckpointPath(const std::string& dir, const StudyJob& job);

// Throws InvalidArgument (naming the fix: delete it) if the checkpoint at `path` is there but a
// resumed run could not use it: not a regular file (a FIFO would block), a header line that does
// not name `job` of `model`, or a line that is not a record. Whether it belongs to the job's
// inputs is known only when the job runs. For a resumed study, before anything is run or removed.
void CheckGridCheckpoint(const std::string& path, const StudyJob& job, const std::string& model);

// Runs the job from `in`. Every process of a split run calls it; the result is complete on rank 0
// (a sweep's in every process, as later jobs may start from its points).
// A resumed job keeps the points in its checkpoint (refused if the checkpoint belongs to other
// inputs); the result is the same byte for byte in its files whatever the threads, the ranks and
// the resumes.
GridJobResult RunGridJob(const StudyJob& job, const GridJobInputs& in, const SimulatorOptions& sim,
                         const GridJobRun& run);

// The job's files (title: "NAME (MODEL)").
GridJobFiles RenderGridJob(const StudyJob& job, const HybridModel& model, const GridJobResult& result);
// The job's picture alone (NAME.svg, as RenderGridJob gives it).
std::string GridJobPlot(const StudyJob& job, const HybridModel& model, const GridJobResult& result);

}  // namespace hybridgait
