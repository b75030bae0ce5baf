// Optimal gaits along a parameter: the optimum of Optimize (optimize.h) followed as a model
// parameter, or the bound max_multiplier, takes a list of values in order. Each value's
// optimization is warm-started from the last successful value's optimum: its optimized parameters
// and its periodic gait (continuous and discrete state), the swept parameter (or the bound) set to
// the new value. Every value uses the bounds the first one used (given, or the defaults around
// the start values), so that the warm starts do not move the box.
//
// A value's optimization succeeds when its final gait is periodic (and within the bound) and it
// ended "optimized" or "not_improved" (a warm start that is already optimal there). A value whose
// optimization fails is recorded with its status; the next value starts from the last success.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/model.h"
#include "hybridgait/optimize/optimize.h"

namespace hybridgait {

// The name that sweeps OptimizeOptions::max_multiplier instead of a model parameter (the
// stability front: the least objective against the bound on the largest multiplier modulus).
inline constexpr char kAlongMaxMultiplier[] = "max_multiplier";

struct OptimalGaitsAlong {
  std::string param;           // a model parameter (not a varied one), or kAlongMaxMultiplier
  std::vector<double> values;  // in the order they are run; at least two
};

struct OptimalGaitPoint {
  double value = 0;      // of the swept parameter (or the bound)
  int warm_start = -1;   // the point whose optimum this one started from; -1: the given start
  bool succeeded = false;
  OptimizeResult result;
};

struct OptimalGaitsResult {
  std::string param;
  std::vector<OptimalGaitPoint> points;  // one per value, in order
  int succeeded() const;                 // points that succeeded
};

// Whether one value's optimization counts as a success of the sweep (see above).
bool OptimalGaitSucceeded(const OptimizeResult& r);

// Called after every value's optimization (point k of n).
using OptimalGaitsCallback = std::function<void(int k, int n, const OptimalGaitPoint&)>;

// Optimizes at each of along.values in order, as described above, from the gait near (y_guess, z)
// at parameters p. Throws InvalidArgument / UnknownName on bad input (fewer than two values, an
// unknown parameter, the swept parameter among options.vary, a value outside the parameter's
// range, a bound outside max_multiplier's range, and everything Optimize refuses, checked at the
// first value); numerical outcomes are the points' statuses.
OptimalGaitsResult OptimalGaits(const HybridModel& model,
                                const Eigen::Ref<const Eigen::VectorXd>& y_guess,
                                const Eigen::Ref<const Eigen::VectorXd>& z,
                                const Eigen::Ref<const Eigen::VectorXd>& p,
                                const OptimizeOptions& options, const OptimalGaitsAlong& along,
                                const OptimalGaitsCallback& progress = {});

}  // namespace hybridgait
