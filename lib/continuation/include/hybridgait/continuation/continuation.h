// Pseudo-arclength continuation of the solutions of F(x, lambda) = 0 in one parameter lambda, with
// stability and bifurcation detection along the branch.
//
// Method (Keller 1977; Allgower & Georg, "Introduction to Numerical Continuation Methods", 1990,
// ch. 2; Kuznetsov, "Elements of Applied Bifurcation Theory", 3rd ed., ch. 10):
// - the branch is a curve u(s) = (x(s), lambda(s)) parametrized by arclength s in the scaled space
//   (x, w lambda), w = ContinuationOptions::parameter_weight;
// - predictor: the unit tangent t_k, the null vector of the n x (n+1) Jacobian [F_x, F_lambda] at
//   the point u_k, oriented so that t_k . t_(k-1) > 0 (at the first point: towards the target, or as
//   ContinuationOptions::initial_direction says);
// - corrector: Newton (or Ceres) on F(u) = 0 together with the arclength condition
//   t_k . (u - u_k) = ds, which stays regular at folds, so the branch passes turning points where a
//   natural-parameter sweep (lambda fixed at each step) stops; Newton iterates as a chord
//   iteration from the previous point's Jacobian (a fresh one where it stops contracting) and
//   ends with one Newton step with the converged point's own Jacobian;
// - adaptive step: ds grows after easy corrections, shrinks and the step is retried after a failed
//   correction (a residual that cannot be evaluated, no convergence, or a tangent that turns more
//   than max_tangent_angle), between min_step and max_step;
// - stops when lambda reaches the target (the last point lies exactly on the target: it is
//   corrected with lambda fixed there), at max_points, or when the branch is lost (no step down to
//   min_step converges).
// Along the branch, at every point: the multipliers (if the problem provides them), the stable flag,
// and between consecutive points the test functions of three codimension-one bifurcations:
// - fold (limit point): the lambda component of the tangent changes sign;
// - period doubling (flip): a real multiplier crosses -1 (located by det(dP/dx + I) = 0);
// - Neimark-Sacker (torus): a complex pair crosses the unit circle (located by
//   prod_{i<j} (mu_i mu_j - 1) = 0, Kuznetsov's bialternate-product test in multiplier form);
// - branch point (symmetry breaking, transcritical): a real multiplier crosses +1 where the branch
//   does not fold, located by det(dP/dx - I) = prod (mu_i - 1) = 0. At a fold the same product
//   changes sign together with the tangent's lambda component (Cramer's rule on the bordered
//   Jacobian), so a sign change of the product alone, the tangent's lambda component keeping its
//   sign, is a branch point (Allgower & Georg, ch. 8; Kuznetsov, sec. 10.2).
// Each detected bifurcation is located on the branch by a safeguarded secant iteration in the
// arclength from the previous point (Brent's rule: bisection where a secant step does not halve
// the step before the last; once the secant has converged, a point just inside the bracket closes
// it), re-correcting at every trial arclength, to bifurcation_tolerance in arclength.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/option_schema.h"
#include "hybridgait/continuation/problem.h"
#include "hybridgait/core/declare_name_table.h"

namespace hybridgait {

namespace option {
// The user-given options of this layer: the continuation's user-given values (continue,
// bifurcations, curve) (OptionSpec: hybridgait/core/option_schema.h; the command line, the study
// reader and IsValid check them).
inline constexpr OptionSpec kTo{"to", OptionType::kReal, -kInf, kInf, false, "0.02",
                                "the end value of the parameter", "End value of the parameter"};
inline constexpr OptionSpec kFrom{"from", OptionType::kReal, -kInf, kInf, false, "0.002",
                                  "the start value of the parameter",
                                  "Start value of the parameter"};
inline constexpr OptionSpec kStep{"step", OptionType::kReal, 0, kInf, true, "0.01",
                                  "an arclength step", "First arclength step"};
inline constexpr OptionSpec kMaxStep{"max_step", OptionType::kReal, 0, kInf, true, "0.02",
                                     "an arclength step", "Largest arclength step"};
inline constexpr OptionSpec kMaxPoints{"max_points", OptionType::kInteger, 2, 1e6, false, "200",
                                       "a number of points", "Most points on the branch"};
}  // namespace option

enum class CorrectorMethod {
  kNewton,  // Newton with a dense LU solve of the (n+1) x (n+1) bordered system (default)
  kCeres,   // Ceres Levenberg-Marquardt on the same n+1 equations
};
inline constexpr NamedValue<CorrectorMethod> kCorrectorMethodNames[] = {
    {CorrectorMethod::kNewton, "newton"},
    {CorrectorMethod::kCeres, "ceres"},
};
HYBRIDGAIT_NAME_TABLE(CorrectorMethod, kCorrectorMethods, "corrector", kCorrectorMethodNames);

enum class FiniteDifferenceScheme {
  kForward,  // n+1 extra residuals per Jacobian
  kCentral,  // 2(n+1) extra residuals per Jacobian, second-order accurate (default)
};

struct ContinuationOptions {
  // Parameter value at which the branch ends [units of lambda]. Required (finite, != start value).
  double target = std::numeric_limits<double>::quiet_NaN();
  // Initial direction of lambda: +1 increasing, -1 decreasing, 0 towards the target.
  int initial_direction = 0;

  // Arclength steps, in the scaled space (x, parameter_weight * lambda).
  double initial_step = 1e-2;
  double min_step = 1e-7;
  double max_step = 1e-1;
  double step_growth = 1.5;   // factor after an easy correction (> 1)
  double step_shrink = 0.5;   // factor after a failed correction (in (0, 1))
  // A correction with at most this many iterations is easy (a Newton corrector's chord
  // correction from the previous point's Jacobian: one more, as it converges linearly).
  int easy_iterations = 3;
  // Weight w of lambda in the arclength norm (> 0). Make w * (range of lambda) comparable with the
  // change of x along the branch.
  double parameter_weight = 1;

  int max_points = 200;  // most points on the branch, the start point included (>= 2)

  CorrectorMethod corrector = CorrectorMethod::kNewton;
  int max_corrector_iterations = 10;    // per correction (>= 1)
  double residual_tolerance = 1e-10;   // convergence: max |F_i| <= this [units of F]
  // Largest angle between the tangents of consecutive points [rad]; a step that turns more is
  // rejected and retried shorter (guards against jumping to another branch).
  double max_tangent_angle = 0.6;

  // Finite-difference Jacobians when the problem has none. Step on u_i: fd_step * max(1, |u_i|).
  FiniteDifferenceScheme fd_scheme = FiniteDifferenceScheme::kCentral;
  double fd_step = 1e-6;

  // Stability and bifurcations (multipliers come from the problem; without them only folds).
  bool detect_bifurcations = true;
  double bifurcation_tolerance = 1e-9;  // located to this width in arclength (> 0)
  int max_location_iterations = 60;
  double complex_tolerance = 1e-7;  // a multiplier with |Im mu| above this is complex

  // True if every option is in range; otherwise false and *why names the option, its value, the
  // valid range and the fix.
  bool IsValid(std::string* why) const;
};

enum class ContinuationStatus {
  kReachedEnd,      // the branch reached options.target; the last point lies on it
  kMaxPoints,       // options.max_points points were computed before reaching the target
  kLostBranch,      // no step down to min_step could be corrected (walker fell, no convergence)
  kNoStartPoint,    // the start point could not be corrected onto F = 0
  kStopped,         // the progress callback asked to stop
};
inline constexpr NamedValue<ContinuationStatus> kContinuationStatusNames[] = {
    {ContinuationStatus::kReachedEnd, "reached_end"},
    {ContinuationStatus::kMaxPoints, "max_points"},
    {ContinuationStatus::kLostBranch, "lost_branch"},
    {ContinuationStatus::kNoStartPoint, "no_start_point"},
    {ContinuationStatus::kStopped, "stopped"},
};
HYBRIDGAIT_NAME_TABLE(ContinuationStatus, kContinuationStatuses, "continuation status",
                      kContinuationStatusNames);

enum class BifurcationType { kFold, kPeriodDoubling, kNeimarkSacker, kBranchPoint };
inline constexpr NamedValue<BifurcationType> kBifurcationTypeNames[] = {
    {BifurcationType::kFold, "fold"},
    {BifurcationType::kPeriodDoubling, "period_doubling"},
    {BifurcationType::kNeimarkSacker, "neimark_sacker"},
    {BifurcationType::kBranchPoint, "branch_point"},
};
HYBRIDGAIT_NAME_TABLE(BifurcationType, kBifurcationTypes, "bifurcation type",
                      kBifurcationTypeNames);
// Inverse of ToString; throws UnknownName (an InvalidArgument) naming the valid types.
inline BifurcationType BifurcationTypeFromString(const std::string& s) {
  return kBifurcationTypes.Parse(s);
}

struct BranchPoint {
  double parameter = 0;       // lambda
  Eigen::VectorXd x;          // the unknowns (n)
  Eigen::VectorXd tangent;    // unit tangent (n+1) in the scaled space (x, w lambda)
  double arclength = 0;       // from the first point of the branch, scaled space
  PointData data;             // named state and outputs (Branch::state_names, output_names)
  bool has_multipliers = false;
  Eigen::VectorXcd multipliers;  // sorted by decreasing modulus; empty if !has_multipliers
  bool stable = false;        // all |mu| < 1 (false if !has_multipliers)
  int corrector_iterations = 0;
  double residual_norm = 0;   // max |F_i| at the point
  double step = 0;            // arclength step that led to this point (0 for the first)

  double MaxAbsMultiplier() const;  // NaN without multipliers
};

struct Bifurcation {
  BifurcationType type = BifurcationType::kFold;
  double parameter = 0;   // lambda at the located point
  int index = 0;          // index of the nearest point of the branch (in arclength)
  Eigen::VectorXd x;      // unknowns at the located point
  PointData data;         // named state and outputs at the located point
  Eigen::VectorXcd multipliers;  // at the located point (empty without multipliers)
  double arclength = 0;
  // Bracket of the location in lambda; |parameter_high - parameter_low| bounds its error.
  double parameter_low = 0;
  double parameter_high = 0;
  bool located = false;   // false: only detected (location failed), parameter interpolated
};

struct Branch {
  std::string parameter;                    // name of lambda
  std::vector<std::string> unknown_names;   // names of BranchPoint::x
  std::vector<std::string> state_names;     // names of PointData::state
  std::vector<std::string> output_names;    // names of PointData::outputs (the problem's)
  double parameter_weight = 1;              // w of the scaled space of tangents and arclengths
  std::vector<BranchPoint> points;
  std::vector<Bifurcation> bifurcations;

  // Index of the output named `name` in output_names, or -1 if the branch has none of that name.
  int OutputIndex(const std::string& name) const;
};

struct ContinuationCounters {
  long points = 0;                 // points computed by this run (the start point included)
  long steps_rejected = 0;         // corrections that failed and were retried shorter
  long corrector_iterations = 0;   // over all corrections (branch, landing, location)
  long residual_evaluations = 0;   // F evaluations (including finite differences)
  long jacobian_evaluations = 0;   // Jacobians (exact or finite differences)
  long location_corrections = 0;   // corrections made while locating bifurcations
  long problem_work = -1;          // the problem's WorkCount() over this run (a limit-cycle
                                   // problem: strides simulated; JSON key "strides"); -1: none
};

struct ContinuationResult {
  ContinuationStatus status = ContinuationStatus::kNoStartPoint;
  std::string message;
  Branch branch;
  ContinuationCounters counters;
  ContinuationOptions options;  // the options it ran with

  bool ok() const { return status == ContinuationStatus::kReachedEnd; }
};

// Called after every new point; return false to stop (status kStopped).
using ContinuationCallback = std::function<bool(const Branch& branch)>;

// Says whether a corrected point `candidate` may follow the branch's last point; false (with *why)
// rejects the step, which is then retried shorter like a step that does not correct.
using ContinuationGuard =
    std::function<bool(const Branch& branch, const BranchPoint& candidate, std::string* why)>;

// Continues from a guess x0 at lambda = lambda0: corrects it with lambda fixed, then follows the
// branch. Throws InvalidArgument if the options are invalid, x0 has the wrong size or is not
// finite, or lambda0 equals options.target. `guard`, if given, vets every new point.
ContinuationResult Continue(ContinuationProblem& problem, const Eigen::VectorXd& x0, double lambda0,
                            const ContinuationOptions& options,
                            const ContinuationCallback& callback = {},
                            const ContinuationGuard& guard = {});

// Resumes a saved branch (for example from ReadBranchJson): keeps its points and bifurcations and
// continues from its last two points (the direction is that of the secant between them; the step
// starts at their distance, clamped to [min_step, max_step]). The branch's unknown names must match
// the problem's; saved outputs are matched to the problem's OutputNames() by name (NaN for an
// output the saved branch does not have). Throws InvalidArgument on fewer than two points, mismatched names or sizes.
ContinuationResult Resume(ContinuationProblem& problem, const Branch& saved,
                          const ContinuationOptions& options,
                          const ContinuationCallback& callback = {});

}  // namespace hybridgait
