// Optimization of periodic gaits with NLopt: minimize a stride output (cost of transport first)
// over chosen parameters (excitation coefficients and system parameters) while the gait stays a
// limit cycle.
//
// Two formulations (Remy's framework offers both with fmincon):
// - inner periodic solve (derivative-free algorithms: BOBYQA, COBYLA, Nelder-Mead, Sbplx): the
//   unknowns are the varied parameters s only; at every evaluation the cycle is found at s with
//   Ceres (CycleFinder, warm-started from the last cycle found) and the objective is its output.
//   A point where no cycle is found is rejected: it gets a penalty worse than every value seen,
//   so the algorithm moves away from it;
// - periodicity as equality constraints (gradient-based: SLSQP, AUGLAG): the unknowns are the
//   cycle's free states x and s, the objective is the output of the stride from x at s, and
//   P(x, s)_periodic - x_periodic = 0 are NLopt equality constraints. Gradients come from
//   StrideJacobian (exact sensitivities for x, central differences for s).
// Either way the result is re-checked: the cycle is found again at the final parameters, with
// its Floquet multipliers, and its periodicity residual is reported.
//
// The varied parameters are scaled to [0, 1] by their bounds for the algorithms. Every varied
// parameter has bounds: given ones, or its layout range intersected with value +- max(|value|,
// 0.1). Runs are deterministic (NLopt's seed is fixed; no threads).
#pragma once

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/model.h"
#include "hybridgait/cycles/cycle.h"

namespace hybridgait {

enum class OptimizeAlgorithm {
  kBobyqa,      // "bobyqa": NLopt LN_BOBYQA, inner periodic solve (default)
  kCobyla,      // "cobyla": LN_COBYLA, inner periodic solve
  kNelderMead,  // "neldermead": LN_NELDERMEAD, inner periodic solve
  kSbplx,       // "sbplx": LN_SBPLX, inner periodic solve
  kSlsqp,       // "slsqp": LD_SLSQP, periodicity as equality constraints, gradients
  kAuglag,      // "auglag": AUGLAG_EQ with LD_SLSQP inside, periodicity as equality constraints
};
const char* ToString(OptimizeAlgorithm a);
// Parses a name above; throws UnknownName listing them.
OptimizeAlgorithm ParseOptimizeAlgorithm(std::string_view name);
// Whether the algorithm uses gradients and periodicity constraints (slsqp, auglag).
bool UsesConstraints(OptimizeAlgorithm a);

struct ParameterBounds {
  std::string name;
  double lower = 0;
  double upper = 0;
};

struct OptimizeOptions {
  std::string objective = "COT";       // a stride output of the model (HybridModel::outputs())
  std::vector<std::string> vary;       // parameters to vary (at least one)
  std::vector<ParameterBounds> bounds;  // for some or all of `vary`; the rest get defaults
  OptimizeAlgorithm algorithm = OptimizeAlgorithm::kBobyqa;
  int max_evaluations = 200;      // objective evaluations, option::kMaxEvals (1..100000)
  double relative_tolerance = 1e-8;  // NLopt xtol_rel on the scaled parameters, (0, 1)
  // Largest periodicity residual (scaled as the cycle search does) accepted for the final gait.
  double periodicity_tolerance = 1e-9;
  // The inner periodic solve, and the final re-check: free/periodic states, integrator, Floquet.
  CycleOptions cycle;
  bool IsValid(std::string* why) const;
};

enum class OptimizeStatus {
  kOptimized,    // NLopt finished with a success code and the final gait is periodic
  kNoStartGait,  // no limit cycle at the start parameters
  kNotPeriodic,  // the final gait did not pass the periodicity re-check
  kFailed,       // NLopt failed (invalid problem, out of memory, roundoff, ...)
};
const char* ToString(OptimizeStatus s);  // "optimized", "no_start_gait", ...

struct OptimizeProgress {
  int evaluation = 0;
  double objective = std::numeric_limits<double>::quiet_NaN();   // at this point (NaN: rejected)
  double violation = std::numeric_limits<double>::quiet_NaN();   // max |periodicity residual|
  double best = std::numeric_limits<double>::quiet_NaN();        // best feasible objective so far
  bool rejected = false;  // no cycle at this point (inner solve)
};

struct OptimizeResult {
  OptimizeStatus status = OptimizeStatus::kFailed;
  std::string message;
  bool ok() const { return status == OptimizeStatus::kOptimized; }
  std::string objective;
  double start_objective = std::numeric_limits<double>::quiet_NaN();
  double final_objective = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> varied;
  Eigen::VectorXd start_values, final_values;  // of the varied parameters
  std::vector<ParameterBounds> bounds;         // as used (given or default)
  double periodicity_residual = std::numeric_limits<double>::quiet_NaN();
  CycleResult start_cycle;  // the gait at the start parameters
  CycleResult cycle;        // the final gait, found again at the final parameters
  int evaluations = 0;
  int rejected = 0;         // evaluations without a cycle (inner solve)
  int nlopt_result = 0;     // NLopt's result code
  std::string nlopt_result_name;     // e.g. "XTOL_REACHED"
  std::string nlopt_result_meaning;  // in words
  OptimizeOptions options;
};

using OptimizeCallback = std::function<void(const OptimizeProgress&)>;

// Minimizes options.objective from the gait found near (y_guess, z) at parameters p. Throws
// InvalidArgument / UnknownName on bad options (unknown objective or parameter, empty vary,
// inverted, non-finite or out-of-domain bounds, a start value outside its bounds); numerical
// outcomes are statuses.
OptimizeResult Optimize(const HybridModel& model, const Eigen::Ref<const Eigen::VectorXd>& y_guess,
                        const Eigen::Ref<const Eigen::VectorXd>& z,
                        const Eigen::Ref<const Eigen::VectorXd>& p, const OptimizeOptions& options,
                        const OptimizeCallback& progress = {});

}  // namespace hybridgait
