// Parameter sweeps: the limit cycle at every point of a grid over one or two parameters, each
// search warm-started from its neighbour's cycle, with its Floquet multipliers, stability, the
// model's named stride outputs (stride_time, speed, step_length, COT, ...) and the status.
//
// Order and warm starts (so that the result does not depend on the schedule or the thread count):
// points are indexed k = j * n1 + i at (values1[i], values2[j]). Column i = 0 is one chain along
// the second parameter, each point from the previous converged point of that column (the first
// from the given guess); every row j is a chain along the first parameter from its column-0
// point. A one-parameter sweep of n values is cut into rows the same way: blocks of
// n1 = SweepRowLength (the least n1 with n1 * n1 >= n) consecutive values, point k the value k,
// the last block shorter; each block's first point starts from the previous block's first point
// (the column chain) and the block is filled as a chain from its first point. A point starts from
// the nearest earlier converged point of its chain; where that search does not converge it is
// tried once more from the given guess. Its `start` says which start gave the result. The chains
// are fixed by the grid alone (never by the thread count or the processes); the workers run each
// point as soon as the point before it in its chain is done (row j as soon as its column point
// is, while the column goes on), so only the first point runs alone.
#pragma once

#include <complex>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/declare_name_table.h"
#include "hybridgait/core/option_schema.h"
#include "hybridgait/core/model.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/scan/parallel.h"

namespace hybridgait {

namespace option {
// The user-given options of this layer: a sweep's grid axis (OptionSpec:
// hybridgait/core/option_schema.h; the command line, the study reader and IsValid check them).
inline constexpr OptionSpec kGridCount{"n", OptionType::kInteger, 1, 100000, false, "11",
                                       "a number of grid values", "Values on a grid axis"};
inline constexpr OptionSpec kGridEnd{"from", OptionType::kReal, -kInf, kInf, false, "0.01",
                                     "an end of the grid", "End of a grid axis"};
}  // namespace option

// The values of one swept parameter.
struct SweepAxis {
  std::string parameter;       // by name
  std::vector<double> values;  // in sweep order (at least one, finite, distinct)
};

// n values from lo to hi, ends included (n >= 2; n == 1 gives {lo}); evenly spaced, or evenly
// spaced in log (lo and hi of the same sign, both non-zero).
std::vector<double> LinearValues(double lo, double hi, int n);
std::vector<double> LogValues(double lo, double hi, int n);

struct SweepOptions {
  std::vector<SweepAxis> axes;  // one or two, distinct parameters
  long max_points = kDefaultGridPoints;  // the grid's size limit (1..10^7; GridSizeProblem)
  // The cycle search at every point (stride map, Ceres limits, Floquet method). Floquet
  // multipliers are computed at every converged point (compute_floquet is forced on).
  CycleOptions cycle;
  int threads = 0;  // 0: one per hardware thread
  bool IsValid(std::string* why) const;
  long Size() const;  // product of the axes' sizes
};

enum class SweepStart {
  kGuess,      // from the given guess (no earlier converged point in its chain)
  kNeighbour,  // from the nearest earlier converged point of its chain
  kRetry,      // the neighbour's start did not converge; converged from the guess
};
inline constexpr NamedValue<SweepStart> kSweepStartNames[] = {
    {SweepStart::kGuess, "guess"},
    {SweepStart::kNeighbour, "neighbour"},
    {SweepStart::kRetry, "retry"},
};
HYBRIDGAIT_NAME_TABLE(SweepStart, kSweepStarts, "sweep start", kSweepStartNames);

struct SweepPoint {
  std::vector<double> values;    // the swept parameters' values, in axis order
  CycleStatus status = CycleStatus::kNoConvergence;
  std::string message;           // empty when converged
  SweepStart start = SweepStart::kGuess;
  int iterations = 0;            // Ceres iterations of the search that gave the result
  Eigen::VectorXd state;         // the cycle's completed section state (or the best point found)
  Eigen::VectorXd discrete_state;
  Eigen::VectorXd outputs;       // HybridModel::outputs() of the cycle stride (NaN if not converged)
  std::vector<std::complex<double>> multipliers;  // non-trivial, by decreasing modulus
  double max_abs_multiplier = 0;  // NaN unless converged with multipliers
  bool stable = false;
  bool converged() const { return status == CycleStatus::kConverged; }
};

struct SweepResult {
  std::vector<std::string> parameters;  // axis names
  std::vector<std::vector<double>> values;  // per axis
  std::vector<std::string> state_names, discrete_state_names, output_names;
  std::vector<SweepPoint> points;  // k = j * n1 + i
  long strides_simulated = 0;      // of this run's searches (points given as done not counted)
};

// The length of the sweep's rows: a two-parameter sweep's first axis, or a one-parameter sweep's
// block of about sqrt(n) values (1 for one value), fixed by the grid alone.
long SweepRowLength(const SweepOptions& options);

// The sweep from the guess (y_guess, z, p), the swept parameters written into p at every point.
// Throws InvalidArgument / UnknownName on invalid options, names or parameter values (every grid
// value is checked against the model's range before any work). With control.done, `given` holds
// the grid's points (Size() of them), of which the done ones are kept and are warm starts of
// their chains. Column 0 is computed whole by every process (control.mine decides only the other
// points and which points are reported by on_point), as every row starts from it; with
// control.send_start and receive_start, each column point is computed once, by the process whose
// row it starts, and the column's start is handed from process to process (`mine` must then give
// whole rows).
SweepResult Sweep(const HybridModel& model, const Eigen::VectorXd& y_guess, const Eigen::VectorXd& z,
                  const Eigen::VectorXd& p, const SweepOptions& options,
                  const GridControl<SweepPoint>& control = {}, const std::vector<SweepPoint>* given = nullptr);

}  // namespace hybridgait
