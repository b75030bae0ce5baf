// Optimization of periodic gaits with NLopt: minimize a stride output (cost of transport first)
// over chosen parameters (excitation coefficients and system parameters) while the gait stays a
// limit cycle.
//
// Two formulations of periodicity (Remy's framework offers both with fmincon):
// - inner periodic solve ("inner"): the unknowns are the varied parameters s only; at every
//   evaluation the cycle is found at s with Ceres (CycleFinder, warm-started from the last cycle
//   found) and the objective is its output. Derivative-free algorithms (BOBYQA, COBYLA,
//   Nelder-Mead, Sbplx) use only the values; gradient algorithms (MMA, CCSAQ, L-BFGS, and SLSQP
//   when asked) get the exact gradient of the objective along the family of cycles by implicit
//   differentiation: with R(x, s) = P(x, s)_periodic - x_periodic = 0 at the cycle,
//   dx/ds = -(dR/dx)^+ dR/ds and dJ/ds = dJ/ds|_x + dJ/dx dx/ds, every derivative from
//   StrideJacobian's exact sensitivities. Their searches start from the best point's cycle moved
//   along dx/ds (when that stride misses periodicity less than the cycle's own), with a budget of
//   8 Ceres iterations, and a cycle found further from the prediction than the prediction moved
//   is another family's (rejected). A point where no cycle is found is rejected: NLopt's
//   algorithms get a penalty worse than every value seen (and a zero gradient), so they move
//   away; BFGS (box_bfgs.h) is told the point has no value, halves its step and bounds the
//   later ones by the longest step that had a gait.
// - periodicity as equality constraints ("constraints"; SLSQP, AUGLAG): the unknowns are the
//   cycle's free states x and s, the objective is the output of the stride from x at s, and
//   R(x, s) = 0 are NLopt equality constraints, with exact gradients. Variables are scaled to the
//   unit box of their bounds, each constraint by the norm of its gradient row at the start and
//   the objective by its start value, so that the quasi-Newton start (the identity) and the
//   merit function's penalty weigh the unknowns alike.
// Either way the result is re-checked: the cycle is found again at the final parameters, with
// its Floquet multipliers, and its periodicity residual is reported.
//
// The varied parameters are scaled to [0, 1] by their bounds for the algorithms. Every varied
// parameter has bounds: given ones, or its layout range intersected with value +- max(|value|,
// 0.1). Runs are deterministic (NLopt's seed is fixed; no threads).
//
// Stability: the objective "max_abs_multiplier" minimizes the largest Floquet multiplier modulus,
// and max_multiplier bounds it (an NLopt inequality constraint, COBYLA). The optimizer sees the
// smooth upper bound phi_64 = ||M^64||_F^(1/64) of the exact monodromy matrix M (stability.h: the
// spectral radius itself has kinks where multipliers collide), computed at every inner cycle;
// the result's start and final objective are the true largest modulus, next to phi_64. The
// multipliers' gradients would need second derivatives of the stride, so both take
// derivative-free algorithms.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/option_schema.h"
#include "hybridgait/core/model.h"
#include "hybridgait/core/declare_name_table.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/optimize/transversality.h"

namespace hybridgait {

namespace option {
// The user-given options of this layer: the optimization's user-given budget and starts
// (OptionSpec: hybridgait/core/option_schema.h; the command line, the study reader and IsValid
// check them).
inline constexpr OptionSpec kMaxEvals{"max_evals", OptionType::kInteger, 1, 100000, false, "200",
                                      "a number of evaluations", "Most objective evaluations"};
inline constexpr OptionSpec kStarts{"starts", OptionType::kInteger, 1, 10000, false, "1",
                                    "a number of starts",
                                    "Optimizations from the given start and random starts within "
                                    "the bounds; the best is kept"};
inline constexpr OptionSpec kSeed{"seed", OptionType::kInteger, 0, 2147483647, false, "1",
                                  "a seed", "Seed of the random starts"};
inline constexpr OptionSpec kMaxMultiplier{
    "max_multiplier", OptionType::kReal, 0, 1e6, true, "1.5", "a bound on the multipliers' modulus",
    "Bound on every Floquet multiplier's modulus (optimize, cobyla)"};
inline constexpr OptionSpec kMinEventRate{
    "min_event_rate", OptionType::kReal, 0, 1, true, "0.01", "a normalized event rate",
    "Least normalized rate of every event crossing of the gait (transversality; inner "
    "formulation: slsqp, mma, ccsaq, cobyla as a constraint, bfgs as the gaits' domain)"};
inline constexpr OptionSpec kInitialStep{
    "initial_step", OptionType::kReal, 0, 1, true, "0.02", "a fraction of the bounds' width",
    "First step of the algorithms with the inner periodic solve, as a fraction of each varied "
    "parameter's bounds"};
}  // namespace option

enum class OptimizeAlgorithm {
  kBobyqa,      // "bobyqa": NLopt LN_BOBYQA, inner periodic solve (default)
  kCobyla,      // "cobyla": LN_COBYLA, inner periodic solve
  kNelderMead,  // "neldermead": LN_NELDERMEAD, inner periodic solve
  kSbplx,       // "sbplx": LN_SBPLX, inner periodic solve
  kSlsqp,       // "slsqp": LD_SLSQP, gradients; periodicity as equality constraints (default) or inner
  kAuglag,      // "auglag": AUGLAG_EQ with LD_SLSQP inside, periodicity as equality constraints
  kMma,         // "mma": LD_MMA (Svanberg's moving asymptotes), gradients, inner periodic solve
  kCcsaq,       // "ccsaq": LD_CCSAQ (conservative convex separable quadratic), gradients, inner
  kLbfgs,       // "lbfgs": LD_LBFGS (limited-memory BFGS with bounds), gradients, inner
  // "bfgs": projected BFGS with a trust radius whose line search halves a step without a gait
  // (box_bfgs.h, not NLopt), gradients, inner
  kBfgs,
};
inline constexpr NamedValue<OptimizeAlgorithm> kOptimizeAlgorithmNames[] = {
    {OptimizeAlgorithm::kBobyqa, "bobyqa"},         {OptimizeAlgorithm::kCobyla, "cobyla"},
    {OptimizeAlgorithm::kNelderMead, "neldermead"}, {OptimizeAlgorithm::kSbplx, "sbplx"},
    {OptimizeAlgorithm::kSlsqp, "slsqp"},           {OptimizeAlgorithm::kAuglag, "auglag"},
    {OptimizeAlgorithm::kMma, "mma"},               {OptimizeAlgorithm::kCcsaq, "ccsaq"},
    {OptimizeAlgorithm::kLbfgs, "lbfgs"},           {OptimizeAlgorithm::kBfgs, "bfgs"},
};
HYBRIDGAIT_NAME_TABLE(OptimizeAlgorithm, kOptimizeAlgorithms, "optimization algorithm",
                      kOptimizeAlgorithmNames);
// Parses a name above; throws UnknownName listing them.
inline OptimizeAlgorithm ParseOptimizeAlgorithm(std::string_view name) {
  return kOptimizeAlgorithms.Parse(name);
}
// Whether the algorithm uses gradients (slsqp, auglag, mma, ccsaq, lbfgs, bfgs).
bool UsesGradients(OptimizeAlgorithm a);

enum class PeriodicityFormulation {
  kInner,        // "inner": the cycle found at every evaluation
  kConstraints,  // "constraints": free states as unknowns, periodicity as equality constraints
};
inline constexpr NamedValue<PeriodicityFormulation> kPeriodicityFormulationNames[] = {
    {PeriodicityFormulation::kInner, "inner"},
    {PeriodicityFormulation::kConstraints, "constraints"},
};
HYBRIDGAIT_NAME_TABLE(PeriodicityFormulation, kPeriodicityFormulations, "periodicity formulation",
                      kPeriodicityFormulationNames);
// Parses "inner" or "constraints"; throws UnknownName listing them.
inline PeriodicityFormulation ParsePeriodicityFormulation(std::string_view name) {
  return kPeriodicityFormulations.Parse(name);
}
// The formulation an algorithm uses by default: constraints for slsqp and auglag, else inner.
PeriodicityFormulation DefaultFormulation(OptimizeAlgorithm a);

struct ParameterBounds {
  std::string name;
  double lower = 0;
  double upper = 0;
};

// The objective that minimizes the gait's stability measure (stability.h) instead of an output.
inline constexpr char kMaxAbsMultiplierObjective[] = "max_abs_multiplier";

struct OptimizeOptions {
  // A stride output of the model (HybridModel::outputs()), or kMaxAbsMultiplierObjective.
  std::string objective = "COT";
  std::vector<std::string> vary;       // parameters to vary (at least one)
  std::vector<ParameterBounds> bounds;  // for some or all of `vary`; the rest get defaults
  OptimizeAlgorithm algorithm = OptimizeAlgorithm::kBobyqa;
  // Periodicity formulation; nullopt: DefaultFormulation(algorithm). Constraints need slsqp or
  // auglag; auglag needs constraints.
  std::optional<PeriodicityFormulation> periodicity;
  int max_evaluations = 200;      // objective evaluations, option::kMaxEvals (1..100000)
  double relative_tolerance = 1e-8;  // NLopt xtol_rel on the scaled parameters, (0, 1)
  // NLopt's first step (nlopt_set_initial_step) with the inner solve, as a fraction of each
  // varied parameter's bounds (option::kInitialStep): small for a start near the edge of the
  // region where gaits exist or within a stability bound (a warm start), whose neighbours a
  // step of a tenth of the box would leave.
  double initial_step = 0.1;
  // Largest periodicity residual (scaled as the cycle search does) accepted for the final gait.
  double periodicity_tolerance = 1e-9;
  // The inner periodic solve, and the final re-check: free/periodic states, integrator, Floquet.
  CycleOptions cycle;
  // Only compare the formulation's exact gradients (objective and, with constraints, each
  // periodicity constraint) with central differences at the start, and report the worst entry
  // (OptimizeResult::gradient_check); no optimization. Needs a gradient algorithm.
  bool check_gradients = false;
  // Optimizations from `starts` points (option::kStarts): the given parameters, then starts - 1
  // drawn uniformly within the bounds from `seed`; run on `threads` threads (0: all cores). The
  // best final gait is kept. Results do not depend on the thread count.
  int starts = 1;
  std::uint64_t seed = 1;
  int threads = 0;
  // Bound R on every Floquet multiplier's modulus, as the constraint phi_64(M) <= R (stability.h,
  // so the true largest modulus ends at or below R). Needs algorithm cobyla.
  std::optional<double> max_multiplier;
  // Bound epsilon on the transversality of the gait's event crossings (transversality.h): the
  // constraint rho_min >= epsilon (option::kMinEventRate), which keeps the optimizer off the edge
  // where an event grazes and the gait ceases to exist. Inner formulation only: an NLopt
  // inequality constraint with its gradient along the cycles (slsqp, mma, ccsaq; cobyla without
  // one), or for bfgs the gaits' domain (a gait closer to grazing has no value).
  std::optional<double> min_event_rate;
  bool IsValid(std::string* why) const;
  // Whether the multipliers are part of the problem (max_multiplier or that objective).
  bool stability() const {
    return max_multiplier.has_value() || objective == kMaxAbsMultiplierObjective;
  }
  PeriodicityFormulation formulation() const {
    return periodicity ? *periodicity : DefaultFormulation(algorithm);
  }
};

enum class OptimizeStatus {
  // NLopt finished with a success code, the final gait is periodic (re-checked) and its
  // objective is below the start's
  kOptimized,
  kNoStartGait,  // no limit cycle at the start parameters
  kNotPeriodic,  // the final gait did not pass the periodicity re-check
  kNotImproved,  // the final gait is periodic but its objective is not below the start's
  kFailed,       // NLopt failed (invalid problem, out of memory, roundoff, ...)
  kGradientsChecked,  // check_gradients: the gradients were compared, nothing was optimized
  kBoundViolated,     // the final gait is periodic but its stability measure exceeds max_multiplier
};
inline constexpr NamedValue<OptimizeStatus> kOptimizeStatusNames[] = {
    {OptimizeStatus::kOptimized, "optimized"},
    {OptimizeStatus::kNoStartGait, "no_start_gait"},
    {OptimizeStatus::kNotPeriodic, "not_periodic"},
    {OptimizeStatus::kNotImproved, "not_improved"},
    {OptimizeStatus::kFailed, "failed"},
    {OptimizeStatus::kGradientsChecked, "gradients_checked"},
    {OptimizeStatus::kBoundViolated, "bound_violated"},
};
HYBRIDGAIT_NAME_TABLE(OptimizeStatus, kOptimizeStatuses, "optimize status", kOptimizeStatusNames);

struct OptimizeProgress {
  int start = 0;  // which start (OptimizeOptions::starts); calls are serialized across starts
  int evaluation = 0;
  double objective = std::numeric_limits<double>::quiet_NaN();   // at this point (NaN: rejected)
  double violation = std::numeric_limits<double>::quiet_NaN();   // max |periodicity residual|
  double best = std::numeric_limits<double>::quiet_NaN();        // best feasible objective so far
  bool rejected = false;  // no cycle at this point (inner solve)
  double stability = std::numeric_limits<double>::quiet_NaN();  // phi_64 (stability problems)
};

// The exact gradients against central differences at the start (check_gradients). Entries are
// derivatives of the functions NLopt sees (scaled as it sees them) with respect to its scaled
// variables; the error of an entry is |exact - central| / max(|central|, 1e-3 max_j |central_j|)
// over its function's row, so a tiny entry of a large row is judged on the row's scale.
struct GradientCheck {
  bool computed = false;
  int entries = 0;           // derivatives compared
  std::string function;      // of the worst entry: "objective" or "periodicity of STATE"
  std::string variable;      // a free state or a varied parameter
  double exact = std::numeric_limits<double>::quiet_NaN();
  double central = std::numeric_limits<double>::quiet_NaN();
  double error = std::numeric_limits<double>::quiet_NaN();  // relative, as above
  double step = std::numeric_limits<double>::quiet_NaN();   // of the central differences
};

// The outcome of one start of a multi-start optimization.
struct StartOutcome {
  OptimizeStatus status = OptimizeStatus::kFailed;
  std::string message;
  Eigen::VectorXd start_values, final_values;  // of the varied parameters
  double start_objective = std::numeric_limits<double>::quiet_NaN();
  double final_objective = std::numeric_limits<double>::quiet_NaN();
  double periodicity_residual = std::numeric_limits<double>::quiet_NaN();
  double final_max_abs_multiplier = std::numeric_limits<double>::quiet_NaN();
  int evaluations = 0;
};

struct OptimizeResult {
  OptimizeStatus status = OptimizeStatus::kFailed;
  std::string message;
  // optimized, or (check_gradients) the gradients were checked
  bool ok() const {
    return status == OptimizeStatus::kOptimized || status == OptimizeStatus::kGradientsChecked;
  }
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
  GradientCheck gradient_check;      // when options.check_gradients
  // The largest non-trivial Floquet multiplier modulus and the stability measure phi_64 of the
  // start gait (stability problems only) and of the final gait (whenever its multipliers are
  // computed); NaN where not computed.
  double start_max_abs_multiplier = std::numeric_limits<double>::quiet_NaN();
  double start_stability_measure = std::numeric_limits<double>::quiet_NaN();
  double final_max_abs_multiplier = std::numeric_limits<double>::quiet_NaN();
  double final_stability_measure = std::numeric_limits<double>::quiet_NaN();
  // The least transversal state-changing event crossing (transversality.h) of the start gait and
  // of the final gait (index -1 where the gait was not found).
  EventCrossing start_crossing, final_crossing;
  // Every start's outcome (one for a single start), and which one the result is (-1: none ended
  // on a periodic gait). start_* above are the first start's (the given parameters); evaluations
  // and rejected are summed over the starts.
  std::vector<StartOutcome> starts;
  int best_start = 0;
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
