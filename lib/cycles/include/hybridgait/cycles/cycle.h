// Limit cycles: fixed points of the stride map, found with Ceres, and their Floquet multipliers.
//
// Unknowns x = [free states; free parameters] (StrideMap). Residual
//
//   r(x) = [ P(y0)_i - y0_i  for each periodic state i ;  extra equations ],
//
// with y0 the guess with the free states of x written in and the section completed. Ceres solves
// min |r|^2 with a trust-region method (Levenberg-Marquardt by default, dogleg as an option). The
// Jacobian is computed by the cost function itself: by central differences of the stride map
// (default; 2 strides per unknown) or exactly from CVODES sensitivities and saltation matrices
// (hybridgait/poincare/stride_derivatives.h; free-parameter columns still by central differences).
// A stride that fails inside the search (the walker fell) makes the cost function return false, so
// Ceres shrinks its trust region and tries a shorter step.
//
// The search has converged when |r_i| <= residual_tolerance * max(1, |ref_i|) for every i, with
// ref_i the periodic state's value or the extra equation's target. Then, optionally, the Floquet
// multipliers of the cycle are computed (hybridgait/cycles/floquet.h).
//
// Example:
//   const auto model = hybridgait::BuiltinModels().Create("simplest_walker");
//   Eigen::VectorXd p = model->DefaultParameters();          // slope 0.009
//   Eigen::VectorXd y = model->DefaultContinuousState();
//   y[model->continuous_states().IndexOf("theta")] = 0.2;
//   y[model->continuous_states().IndexOf("dtheta")] = -0.2;
//   hybridgait::CycleOptions options;
//   options.floquet.method = hybridgait::FloquetMethod::kExact;
//   const hybridgait::CycleResult c =
//       hybridgait::FindCycle(*model, y, model->DefaultDiscreteState(), p, options);
//   if (c.converged()) { /* c.state, c.stride_time, c.floquet.multipliers, c.floquet.stable */ }
//   else { /* c.status, c.message */ }
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/declare_name_table.h"
#include "hybridgait/core/option_schema.h"
#include "hybridgait/core/model.h"
#include "hybridgait/cycles/floquet.h"
#include "hybridgait/poincare/stride_map.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait {

namespace option {
// The user-given options of this layer: the cycle search's user-given limits (find-cycle, sweep
// jobs) (OptionSpec: hybridgait/core/option_schema.h; the command line, the study reader and
// IsValid check them).
inline constexpr OptionSpec kMaxIterations{"max_iterations", OptionType::kInteger, 1, 10000, false,
                                           "50", "a number of iterations",
                                           "Most Ceres iterations"};
// Above 1e-4 a guess that merely walks "converges" (1 did, at the first iteration, from a state
// 0.01 away from the cycle).
inline constexpr OptionSpec kResidualTolerance{
    "residual_tolerance", OptionType::kReal, 0, 1e-4, true, "1e-10", "a tolerance",
    "Converged when max |P(x) - x| is at most this (relative to max(1, |value|))"};
inline constexpr OptionSpec kSegments{
    "segments", OptionType::kInteger, 1, 1000, false, "2", "a number of segments",
    "Multiple shooting: segments of the stride map, whole strides each (default one per stride)"};
}  // namespace option

// An equation that closes the system when parameters are free (one per free parameter,
// normally): a stride output of the model (HybridModel::outputs(): stride_time, and e.g.
// step_length, speed, COT) prescribed to a target value, in the output's unit.
struct ExtraEquation {
  std::string output = "stride_time";
  double target = 0;
};

enum class TrustRegionStrategy {
  kLevenbergMarquardt,  // "lm" (default)
  kDogleg,              // "dogleg" (Powell's dogleg)
};
inline constexpr NamedValue<TrustRegionStrategy> kTrustRegionStrategyNames[] = {
    {TrustRegionStrategy::kLevenbergMarquardt, "lm"},
    {TrustRegionStrategy::kDogleg, "dogleg"},
};
HYBRIDGAIT_NAME_TABLE(TrustRegionStrategy, kTrustRegionStrategies, "trust-region strategy",
                      kTrustRegionStrategyNames);

enum class CycleJacobian {
  kCentralDifference,  // "central_difference": 2 strides per unknown
  // "exact": sensitivities + saltation matrices. CVODE methods: the plain stride, then its
  // sensitivities (CVODES); dopri5: one integration of [y; S] gives the residual and the
  // derivatives (the residual then differs from the plain map's at the level of the tolerances).
  kExact,
};
inline constexpr NamedValue<CycleJacobian> kCycleJacobianNames[] = {
    {CycleJacobian::kCentralDifference, "central_difference"},
    {CycleJacobian::kExact, "exact"},
};
HYBRIDGAIT_NAME_TABLE(CycleJacobian, kCycleJacobians, "cycle Jacobian", kCycleJacobianNames);

// The periodicity formulation of the search.
enum class Shooting {
  kSingle,    // "single": unknowns x = the cycle's start; residual P(x) - x over all the strides
  // "multiple": the strides cut into segments (whole strides each), every segment's start an
  // unknown, continuity at each junction and periodicity at the end as equations
  // (src/multiple_shooting.h). Better conditioned for long or strongly unstable strides.
  kMultiple,
};
inline constexpr NamedValue<Shooting> kShootingNames[] = {
    {Shooting::kSingle, "single"},
    {Shooting::kMultiple, "multiple"},
};
HYBRIDGAIT_NAME_TABLE(Shooting, kShootings, "shooting", kShootingNames);

struct CycleOptions {
  // Simulator options, strides per map, free / periodic states and free parameters by name.
  StrideMapOptions stride_map;
  std::vector<ExtraEquation> extra_equations;
  TrustRegionStrategy trust_region = TrustRegionStrategy::kLevenbergMarquardt;
  CycleJacobian jacobian = CycleJacobian::kCentralDifference;
  Shooting shooting = Shooting::kSingle;
  // Multiple shooting: segments of the stride map, each of stride_map.strides / segments strides
  // (so a divisor of strides; 0: one segment per stride). Single shooting: 0 or 1. Range 0..1000.
  // Multiple shooting needs every section coordinate free and no free parameter.
  int segments = 0;
  // Central differences: h_i = jacobian_relative_step * max(1, |x_i|). Range (0, 1e-2].
  double jacobian_relative_step = 1e-6;
  int max_iterations = 50;  // Ceres iterations, range option::kMaxIterations (1..10000)
  // Converged when |r_i| <= residual_tolerance * max(1, |ref_i|) (ref_i: the periodic state's
  // value, or the extra equation's target). At rtol 1e-10 the stride map itself is good to ~1e-10.
  double residual_tolerance = 1e-10;
  // The Jacobian counts as singular when its reciprocal condition number (smallest over largest
  // singular value) is below this. Range [0, 1).
  double singular_tolerance = 1e-12;
  bool compute_floquet = true;  // Floquet multipliers of a converged cycle
  FloquetOptions floquet;

  bool IsValid(std::string* why) const;
};

enum class CycleStatus {
  kConverged,         // every |r_i| within residual_tolerance (relative, see CycleOptions)
  kFellFromGuess,     // the stride from the initial guess failed (the walker falls from it)
  kStrideFailed,      // strides failed along the search and Ceres could not find a way around
  kSingularJacobian,  // the Jacobian is singular (rank-deficient): no isolated cycle here
  kMaxIterations,     // max_iterations reached with max |r| above tolerance
  kNoConvergence,     // Ceres stopped (no further progress) with max |r| above tolerance
};
inline constexpr NamedValue<CycleStatus> kCycleStatusNames[] = {
    {CycleStatus::kConverged, "converged"},
    {CycleStatus::kFellFromGuess, "fell_from_guess"},
    {CycleStatus::kStrideFailed, "stride_failed"},
    {CycleStatus::kSingularJacobian, "singular_jacobian"},
    {CycleStatus::kMaxIterations, "max_iterations"},
    {CycleStatus::kNoConvergence, "no_convergence"},
};
HYBRIDGAIT_NAME_TABLE(CycleStatus, kCycleStatuses, "cycle status", kCycleStatusNames);

struct CycleResult {
  CycleStatus status = CycleStatus::kNoConvergence;
  std::string message;  // why it stopped, in words (and the simulator's reason when a stride failed)
  bool converged() const { return status == CycleStatus::kConverged; }

  double residual = std::numeric_limits<double>::quiet_NaN();  // max |r_i| at `unknowns`
  Eigen::VectorXd residuals;
  std::vector<std::string> residual_names;  // periodic state names, then the extra equations' outputs
  std::vector<std::string> unknown_names;   // free states, then free parameters
  Eigen::VectorXd unknowns;                 // best x found
  int iterations = 0;                       // Ceres iterations
  long strides_simulated = 0;               // by the search (Floquet strides are counted there)
  // Exact Jacobian with Dormand-Prince: residual evaluations whose stride was integrated with its
  // sensitivities in one pass (their strides are in strides_simulated), and how many of them gave
  // no Jacobian (rejected candidates, the final point) and so paid their sensitivities for nothing.
  long one_pass_evaluations = 0;
  long one_pass_unused = 0;
  std::string solver_report;                // Ceres' one-line summary (empty if Ceres did not run)
  // Shooting segments (1 for single shooting) and, for multiple shooting, every segment's start
  // (row k: segment k's free states; row 0 is `unknowns`). With multiple shooting `residuals` are
  // the junctions' (named "state@k" for junction k) and then the closing periodicity's.
  int segments = 1;
  Eigen::MatrixXd segment_starts;

  // The cycle (or the best point found): full continuous state on the section (completed),
  // discrete state, parameters (free ones as solved), stride time, speed if the model defines
  // a speed output, and the events of the cycle stride (time, y_minus, y_plus, z per event).
  Eigen::VectorXd state;
  Eigen::VectorXd discrete_state;
  Eigen::VectorXd parameters;
  double stride_time = std::numeric_limits<double>::quiet_NaN();
  std::optional<double> speed;  // the output "speed", where the model declares it
  Eigen::VectorXd outputs;      // HybridModel::outputs() of the cycle stride
  EventLog events;

  bool floquet_computed = false;  // compute_floquet and converged
  FloquetResult floquet;
  CycleOptions options;  // the options it ran with
};

class StrideJacobian;
namespace cycles_internal {
class MultipleShooting;
}

// Reusable limit-cycle finder: one stride map (simulator and integrator memory), one Jacobian and
// one Floquet calculator (their sensitivity memory) for any number of searches. The multipliers
// start from the search's last stride instead of simulating it again. Not thread-safe; one per
// thread.
class CycleFinder {
 public:
  // Throws InvalidArgument if !options.IsValid(), there is no unknown, fewer residuals than
  // unknowns; UnknownName for unknown state, parameter or output names.
  CycleFinder(const HybridModel& model, CycleOptions options = {});
  ~CycleFinder();
  CycleFinder(const CycleFinder&) = delete;
  CycleFinder& operator=(const CycleFinder&) = delete;

  // Searches from the guess (y_guess, z, p): free states and free parameters start at their values
  // there, the rest stay fixed. Throws InvalidArgument on wrong sizes or non-finite values.
  CycleResult Find(const Eigen::Ref<const Eigen::VectorXd>& y_guess,
                   const Eigen::Ref<const Eigen::VectorXd>& z,
                   const Eigen::Ref<const Eigen::VectorXd>& p);

  StrideMap& stride_map() { return *map_; }
  const CycleOptions& options() const { return options_; }

 private:
  const HybridModel& model_;
  CycleOptions options_;
  std::unique_ptr<StrideMap> map_;
  std::unique_ptr<StrideJacobian> jacobian_;
  std::unique_ptr<FloquetCalculator> floquet_;
  // Multiple shooting: the map of one segment, its Jacobian, and the solver (null otherwise).
  std::unique_ptr<StrideMap> segment_map_;
  std::unique_ptr<StrideJacobian> segment_jacobian_;
  std::unique_ptr<cycles_internal::MultipleShooting> multiple_;
};

// One-shot convenience: CycleFinder(model, options).Find(y_guess, z, p).
CycleResult FindCycle(const HybridModel& model, const Eigen::Ref<const Eigen::VectorXd>& y_guess,
                      const Eigen::Ref<const Eigen::VectorXd>& z,
                      const Eigen::Ref<const Eigen::VectorXd>& p, const CycleOptions& options = {});

}  // namespace hybridgait
