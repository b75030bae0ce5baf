// Basin of attraction of a gait: a grid of perturbations of the cycle's section state in two
// chosen section coordinates (the others kept, dependent ones completed), each simulated stride
// by stride: does it return to the cycle within max_strides, fall, or settle on another gait?
// Grid points run in parallel (one stride map per worker); results are in grid order.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/declare_name_table.h"
#include "hybridgait/core/option_schema.h"
#include "hybridgait/core/model.h"
#include "hybridgait/poincare/stride_map.h"
#include "hybridgait/scan/parallel.h"

namespace hybridgait {

namespace option {
// The user-given options of this layer: a basin's grid and walks (OptionSpec:
// hybridgait/core/option_schema.h; the command line, the study reader and IsValid check them).
inline constexpr OptionSpec kBasinCount{"n", OptionType::kInteger, 2, 2000, false, "21",
                                        "a number of grid values", "Values on a basin axis"};
inline constexpr OptionSpec kBasinMaxStrides{"max_strides", OptionType::kInteger, 1, 100000, false,
                                             "50", "a number of strides",
                                             "Strides before a perturbed walk counts as undecided"};
}  // namespace option

struct BasinOptions {
  std::string x_state, y_state;  // two distinct section coordinates (not dependent, not fixed)
  double x_lo = 0, x_hi = 0;     // grid of absolute values, ends included
  double y_lo = 0, y_hi = 0;
  int nx = 21, ny = 21;          // 2..2000 each, nx * ny <= max_points
  long max_points = kDefaultBasinGridPoints;  // the grid's size limit (1..10^7; GridSizeProblem)
  int max_strides = 50;          // 1..10^5
  // Returned: every section coordinate within tolerance * max(1, |cycle value|) of the cycle.
  // Also the tolerance of the period test for other gaits. Range (0, 1e-2].
  double tolerance = 1e-6;
  int max_period = 8;            // other gaits: periods 1..max_period (<= max_strides / 2)
  int threads = 0;               // 0: one per hardware thread
  StrideMapOptions map;          // the simulator (strides per map is forced to 1)
  bool IsValid(std::string* why) const;
};

enum class BasinOutcome {
  kReturns,    // back at the cycle within max_strides
  kFalls,      // a stride failed (the walker fell)
  kOtherGait,  // settled on a periodic gait that is not the cycle (period recorded)
  kUndecided,  // none of these within max_strides (slow convergence, chaos)
};
inline constexpr NamedValue<BasinOutcome> kBasinOutcomeNames[] = {
    {BasinOutcome::kReturns, "returns"},
    {BasinOutcome::kFalls, "falls"},
    {BasinOutcome::kOtherGait, "other_gait"},
    {BasinOutcome::kUndecided, "undecided"},
};
HYBRIDGAIT_NAME_TABLE(BasinOutcome, kBasinOutcomes, "basin outcome", kBasinOutcomeNames);

struct BasinCell {
  BasinOutcome outcome = BasinOutcome::kUndecided;
  int strides = 0;   // strides completed (for kReturns: the strides it took)
  int period = 0;    // kOtherGait: the other gait's period
  Eigen::VectorXd final_state;  // section state after the last completed stride
  std::string message;          // kFalls: the simulator's reason
};

struct BasinResult {
  std::string x_state, y_state;
  std::vector<double> x, y;       // grid values
  std::vector<BasinCell> cells;   // cells[j * nx + i] at (x[i], y[j])
  double return_fraction = 0;     // cells that return / all cells
  long strides_simulated = 0;     // by this run (cells given as done not counted)
};

// `cycle` is the gait's full state on the section (as FindCycle returns it), z its discrete
// state, p the parameters. Throws UnknownName / InvalidArgument (naming the fix) on an unknown or
// non-section coordinate or invalid options, before any work.
// With control.done, `given` holds every cell (nx * ny), of which the done ones are kept.
BasinResult Basin(const HybridModel& model, const Eigen::VectorXd& cycle, const Eigen::VectorXd& z,
                  const Eigen::VectorXd& p, const BasinOptions& options,
                  const GridControl<BasinCell>& control = {}, const std::vector<BasinCell>* given = nullptr);

}  // namespace hybridgait
