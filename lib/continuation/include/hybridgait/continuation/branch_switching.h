// Branch switching at the bifurcations a continuation located, and their normal-form coefficients.
//
// The problems are maps: F(x, lambda) = P(x; lambda) - x, so that dP/dx = F_x + I (a
// FixedPointProblem, or a LimitCycleProblem whose free and periodic states are the same: the
// stride map on the section).
//
// Period doubling (flip). At a located point (x*, lambda*) where dP/dx has the simple multiplier -1
// with eigenvector q, P∘P has a pitchfork: besides the fixed points of P, its fixed points
// x* ± eps q + O(eps^2) at lambda* + O(eps^2), the two phases of the period-2 orbit. The first
// point of that branch is corrected, on the problem of the doubled map, from x* + a q with the
// linear condition q . (x - x*) = a (q of unit length in the scaled space (x, w lambda)), which
// leaves lambda free: the correction lands on whichever side of lambda* the period-2 branch lies
// (Kuznetsov, "Elements of Applied Bifurcation Theory", 3rd ed., sec. 10.3.2 and 10.4).
//
// Branch point. Where a real multiplier crosses +1 without a fold, the Jacobian [F_x, F_lambda]
// has a two-dimensional null space: the old branch's tangent t1 and a second direction t2 (the
// component of the null space orthogonal to t1, from the two smallest right singular vectors).
// The new branch's points are corrected from u_b ± a t2 with t2 . (u - u_b) = ±a (Keller 1977;
// Allgower & Georg, ch. 8): two daughters, one on each side (for a symmetric pitchfork of P∘P, the
// two phases of one period-2 gait).
//
// Normal forms (Kuznetsov, sec. 4.4, 4.5 and 5.4, with A = dP/dx, A q = ±q, A^T p = ±p, <p, q> = 1,
// B and C the second and third derivatives of P at x*, by central differences of the map along
// q and (I - A)^{-1} B(q, q)):
// - period doubling: c = 1/6 <p, C(q,q,q)> + 1/2 <p, B(q, (I - A)^{-1} B(q,q))>. c > 0:
//   supercritical (the period-2 orbit exists where the fixed point has lost stability through -1,
//   and is born stable if no other multiplier is outside the unit circle); c < 0: subcritical (it
//   exists on the stable side and is born unstable). With mu(lambda) the critical multiplier, the
//   period-2 orbit's amplitude eta = <p, x - x*> satisfies lambda - lambda* = -c eta^2 / mu'
//   to leading order, mu' = d mu / d lambda.
// - fold: a = 1/2 <p, B(q,q)>; the branch lies, near the fold, on the side
//   sign(lambda - lambda*) = -sign(a <p, F_lambda>).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/continuation/continuation.h"
#include "hybridgait/core/declare_name_table.h"
#include "hybridgait/continuation/problem.h"

namespace hybridgait {

struct BranchSwitchOptions {
  // Distance a of the first point of a new branch from the bifurcation along the new direction, in
  // the scaled space (x, w lambda) [units of x] (> 0). Halved (down to min_amplitude) when the
  // correction fails, does not leave the old branch, or lands more than a / 4 from its
  // prediction u* + a d (a steep pitchfork, lambda - lambda* = kappa a^2 with kappa a > 1/4, is
  // started closer to its tip).
  double amplitude = 2e-3;
  double min_amplitude = 1e-5;
  // Relative central-difference step of the normal-form derivatives along q:
  // h = normal_form_step * max(1, |x*|); a quarter of it, then a sixteenth, where the map cannot
  // be evaluated at a displaced point.
  double normal_form_step = 1e-2;

  bool IsValid(std::string* why) const;
};

// The first point of a new branch.
struct BranchStart {
  Eigen::VectorXd x;
  double parameter = 0;
  // Unit direction (n+1) of the new branch at the bifurcation, in the scaled space, pointing
  // from the bifurcation to this point.
  Eigen::VectorXd direction;
  int side = 0;  // sign(parameter - bifurcation's parameter): +1 above, -1 below, 0 on it
  double amplitude = 0;  // the distance a it was corrected at
};

struct BranchSwitch {
  bool ok = false;
  std::string message;               // on failure: why no new branch was found
  std::vector<BranchStart> starts;   // period doubling: one; branch point: one per side found
};

// The first point of the period-2 branch at a located period doubling `pd` of a branch of
// `parent`; `doubled` is the problem of the doubled map P∘P (same unknowns, same parameter).
// `options` are the continuation's (weight, tolerances, corrector). A start is accepted only if it
// is a fixed point of the doubled map to options.residual_tolerance and not of P (its residual on
// `parent` above 100 times that tolerance). Throws InvalidArgument if `pd` is not a period
// doubling, was not located, or the problems' dimensions differ; a failure to find the new branch
// is ok = false with the reason.
BranchSwitch SwitchAtPeriodDoubling(ContinuationProblem& parent, ContinuationProblem& doubled,
                                    const Bifurcation& pd, const ContinuationOptions& options,
                                    const BranchSwitchOptions& switching = {});

// The first points of the second branch through a located branch point `bp` of `branch` (whose
// points give the old branch's tangent), on `problem`. A start is accepted if it is a solution to
// the tolerance and lies off the old branch (its distance from the old branch's tangent line
// through the branch point at least a / 2). Throws InvalidArgument if `bp` is not a located
// branch point of `branch`; a failure is ok = false with the reason.
BranchSwitch SwitchAtBranchPoint(ContinuationProblem& problem, const Branch& branch,
                                 const Bifurcation& bp, const ContinuationOptions& options,
                                 const BranchSwitchOptions& switching = {});

// A guard (Continue's `guard`) for a new branch born at the bifurcation `at` of `old`: it rejects a
// step whose corrected point is less than half as far from `old` (the polyline of its points and
// `at` in the scaled space (x, parameter_weight lambda)) as the new branch's last point. Such a
// corrector has converged back onto the old branch, which a period doubling's parent is (a fixed
// point of the doubled map too) and which a branch point's daughters cross; the step is retried
// shorter. A new branch that really returns to the old one (a bubble between two doublings)
// approaches it no faster than halving its distance per step.
ContinuationGuard AwayFromOldBranch(const Branch& old, const Bifurcation& at,
                                    double parameter_weight);

enum class Criticality {
  kSupercritical,  // period doubling (or branch point): the new branch is born on the unstable side
  kSubcritical,    // the new branch is born on the stable side
  kDegenerate,     // the coefficient vanishes to its accuracy
  kNotApplicable,  // a fold or a Neimark-Sacker point (no criticality of this kind)
};
inline constexpr NamedValue<Criticality> kCriticalityNames[] = {
    {Criticality::kSupercritical, "supercritical"},
    {Criticality::kSubcritical, "subcritical"},
    {Criticality::kDegenerate, "degenerate"},
    {Criticality::kNotApplicable, "not_applicable"},
};
HYBRIDGAIT_NAME_TABLE(Criticality, kCriticalities, "criticality", kCriticalityNames);

struct NormalForm {
  bool ok = false;
  std::string message;  // on failure
  // Period doubling: c; fold: a (see above).
  double coefficient = 0;
  Criticality criticality = Criticality::kNotApplicable;
  // Side of the bifurcation's parameter on which the new branch (period doubling) or the branch
  // itself (fold) lies: +1 above, -1 below; 0 if degenerate.
  int side = 0;
  // Period doubling: d mu / d lambda of the critical multiplier, and the predicted
  // (lambda - lambda*) / eta^2 = -c / mu' of the period-2 orbit; fold: <p, F_lambda>.
  double multiplier_slope = 0;
  double parameter_curvature = 0;
  Eigen::VectorXd q, p;  // right and left critical eigenvectors, <p, q> = 1, |q| = 1
};

// The normal-form coefficient of the located period doubling or fold `bif` on `problem` (a
// branch of F = P - x); other types: ok with kNotApplicable. The side where the fixed point is
// unstable comes from the multiplier's slope. Throws InvalidArgument for a bifurcation that was
// not located.
NormalForm ComputeNormalForm(ContinuationProblem& problem, const Bifurcation& bif,
                             const ContinuationOptions& options,
                             const BranchSwitchOptions& switching = {});

}  // namespace hybridgait
