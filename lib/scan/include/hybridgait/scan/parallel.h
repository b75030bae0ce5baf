// ParallelFor: the points of a grid on several threads, each point computed once by exactly one
// worker. Results are written by index, so they come out in grid order whatever the schedule,
// and a worker's state (its simulator) is its own: no shared mutable state between workers.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "hybridgait/core/option_schema.h"

namespace hybridgait {

namespace option {
// The user-given options of this layer: the grids' user-given sizes and threads (sweep, basin,
// orbit_diagram; optimize's starts) (OptionSpec: hybridgait/core/option_schema.h; the command line,
// the study reader and IsValid check them).
inline constexpr OptionSpec kThreads{"threads", OptionType::kInteger, 1, 1024, false, "2",
                                     "a number of threads",
                                     "Worker threads of the grid jobs (sweep, basin, orbit_diagram)"};
inline constexpr OptionSpec kGridPointLimit{"max_points", OptionType::kInteger, 1, 1e7, false,
                                            "10000", "a number of grid points",
                                            "Most points of the grid (a guard against typos)"};
inline constexpr OptionSpec kScanTolerance{"tolerance", OptionType::kReal, 0, 1e-2, true, "1e-6",
                                           "a relative tolerance",
                                           "Two section states are the same within this"};
inline constexpr OptionSpec kMaxPeriod{"max_period", OptionType::kInteger, 1, 50000, false, "8",
                                       "a period", "Longest period looked for"};
}  // namespace option

// Worker threads for `requested` (0: one per hardware thread, at least 1), never more than n.
int WorkerCount(int requested, long n);

// Calls body(worker, i) for every i in [0, n), on WorkerCount(threads, n) workers (worker in
// [0, workers)); points are handed out in increasing order as workers become free. The first
// exception thrown by a body is rethrown here after every worker has stopped (the remaining
// points are not started).
void ParallelFor(long n, int threads, const std::function<void(int worker, long i)>& body);

// The size limit of a grid (`max_points`, a guard against a typo that would start a week-long
// run): its default for sweeps and orbit diagrams, for basins, and its range (as the option
// schema's kGridPointLimit). The one place the rule is written: the scan options' IsValid and the
// study reader (which names the line of the file) both call GridSizeProblem.
inline constexpr long kDefaultGridPoints = 100000;
inline constexpr long kDefaultBasinGridPoints = 1000000;
// Empty if `max_points` is in range and a grid of `points` points (counted in double, so that
// large axes do not overflow) is within it; else the problem and its fix, one line.
std::string GridSizeProblem(double points, long max_points);
// The work limit of one grid job: at most kMaxGridStrides strides in all (points x the strides
// each may take), so that a job of a million values of a million strides each is refused before it
// starts rather than run for years. Empty if within it; else the problem and its fix, one line.
inline constexpr double kMaxGridStrides = 1e9;
std::string GridWorkProblem(double points, double strides_per_point);

// Progress and resumption of a grid run, shared by the scan layer's grid jobs (Point: SweepPoint,
// BasinCell, OrbitDiagramPoint).
template <typename Point>
struct GridControl {
  // Points already computed (by an interrupted run, or by another process): done[k] true means
  // the result's points[k] is given as it was and is not computed again. Empty: none.
  std::vector<char> done;  // char rather than bool: no bit packing
  // Points this process computes: nullptr means all. Others are left as they are (not done).
  std::function<bool(long k)> mine;
  // Called after every newly computed point, one call at a time (under a lock), in completion order.
  // `point` is the finished result of point k.
  std::function<void(long k, const Point& point)> on_point;
  // A chain that crosses processes (a sweep's column when `mine` gives whole rows to several
  // processes, as the MPI split does). Each chain point is then computed by the process it is
  // `mine` for, which hands the start of the next chain point to the process that computes that
  // one: send_start(next, start, point) with `start` the index of the chain's last converged point
  // so far (-1: none) and `point` that point (nullptr when none); receive_start(next, &point) in
  // the other process returns `start` and fills `point`. Called from the workers, never two at
  // a time in one process. Both empty: every process computes the whole chain itself.
  std::function<void(long next, long start, const Point* point)> send_start;
  std::function<long(long next, Point* point)> receive_start;
};

}  // namespace hybridgait
