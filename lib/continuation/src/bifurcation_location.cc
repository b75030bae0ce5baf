// Bifurcations between consecutive branch points: detection by the sign of the test functions,
// location by a safeguarded secant in the arclength.
#include <algorithm>
#include <cmath>
#include <utility>

#include "continuation_engine.h"

namespace hybridgait::continuation_internal {

namespace {

double TestValue(BifurcationType type, const TestValues& v) {
  switch (type) {
    case BifurcationType::kFold:
      return v.fold;
    case BifurcationType::kPeriodDoubling:
      return v.pd;
    case BifurcationType::kNeimarkSacker:
      return v.ns;
    case BifurcationType::kBranchPoint:
      return v.bp;
  }
  return 0;
}

}  // namespace

// Detects bifurcations between point k (in the branch) and the new point p at arclength s1
// from it, and locates each.
void Tracer::Detect(int k, const BranchPoint& p, double s1, const MatrixXd& jk,
                    const MatrixXd& jp) {
  const BranchPoint& pk = r_.branch.points[static_cast<size_t>(k)];
  const TestValues a = e_.Tests(pk), b = e_.Tests(p);
  const bool fold = a.fold * b.fold < 0;
  if (fold) Locate(BifurcationType::kFold, k, p, s1, jk, jp);
  if (a.has_mu && b.has_mu) {
    // det(dP/dx - I) changes sign at a fold too; without a fold it is a branch point.
    if (!fold && a.bp * b.bp < 0) Locate(BifurcationType::kBranchPoint, k, p, s1, jk, jp);
    if (a.pd * b.pd < 0 || a.real_below_minus_one != b.real_below_minus_one) {
      Locate(BifurcationType::kPeriodDoubling, k, p, s1, jk, jp);
    }
    if (a.ns * b.ns < 0 && a.complex_outside != b.complex_outside) {
      Locate(BifurcationType::kNeimarkSacker, k, p, s1, jk, jp);
    }
  }
}

// The corrected point at arclength s from point k (along its tangent), for s in (0, s1), and
// its Jacobian; `nearby` is the Jacobian at a point near it (for the chord corrector, unless
// near_branch_point).
bool Tracer::PointAt(int k, const BranchPoint& p1, double s1, double s, const MatrixXd& nearby,
                     bool near_branch_point, BranchPoint* q, MatrixXd* jq) {
  const BranchPoint& pk = r_.branch.points[static_cast<size_t>(k)];
  const VectorXd uk = e_.Scaled(pk.x, pk.parameter);
  const VectorXd u1 = e_.Scaled(p1.x, p1.parameter);
  const VectorXd& tk = pk.tangent;
  ++r_.counters.location_corrections;
  // The cubic Hermite guess through both points along their tangents: near a branch point, where
  // a second branch crosses this one, a chord's error (the step squared) can exceed the distance
  // to the other branch and Newton lands there; the cubic's error is of the step's fourth power.
  const double h = (u1 - uk).norm();
  const double tau = s / s1;
  const double h00 = (1 + 2 * tau) * (1 - tau) * (1 - tau), h10 = tau * (1 - tau) * (1 - tau);
  const double h01 = tau * tau * (3 - 2 * tau), h11 = tau * tau * (tau - 1);
  VectorXd guess = uk + tau * (u1 - uk);
  if (p1.tangent.size() == tk.size() && p1.tangent.dot(u1 - uk) > 0 && tk.dot(u1 - uk) > 0) {
    guess = h00 * uk + h10 * h * tk + h01 * u1 + h11 * h * p1.tangent;
  }
  // Newton with fresh Jacobians near a branch point, where the bordered Jacobian is nearly
  // singular and a chord iteration from a neighbour's can land on the crossing branch.
  Correction c = e_.Correct(guess, tk, tk.dot(uk) + s, nullptr, near_branch_point ? nullptr : &nearby);
  std::string why;
  return c.ok && e_.MakePoint(c, nullptr, tk, q, jq, &why);
}

// Safeguarded secant on the test function in the arclength s from point k (Brent's rule, and a
// closing point just inside the bracket once the secant has converged).
void Tracer::Locate(BifurcationType type, int k, const BranchPoint& p1, double s1,
                    const MatrixXd& jk, const MatrixXd& jp) {
  const BranchPoint& pk = r_.branch.points[static_cast<size_t>(k)];
  double sa = 0, sb = s1;
  double fa = TestValue(type, e_.Tests(pk)), fb = TestValue(type, e_.Tests(p1));
  BranchPoint qa = pk, qb = p1;
  MatrixXd ja = jk, jb = jp;  // F's Jacobians at qa and qb
  const bool branch_point = type == BifurcationType::kBranchPoint;
  Bifurcation bif;
  bif.type = type;
  bool located = fa * fb < 0;
  // The two latest evaluations (the secant's points; the latest is always an end of the
  // bracket), and the step before the last (Brent's safeguard: a secant step must at least halve
  // it, else the bracket is bisected).
  double s_old = sa, f_old = fa, s_new = sb, f_new = fb;
  double last_step = sb - sa, step_before = 2 * (sb - sa);
  const double tol = o_.bifurcation_tolerance;
  for (int it = 0; located && it < o_.max_location_iterations && sb - sa > tol; ++it) {
    const double width = sb - sa;
    double sc = s_new - f_new * (s_new - s_old) / (f_new - f_old);
    if (!(sc > sa && sc < sb) || !(std::abs(sc - s_new) <= 0.5 * step_before)) {
      sc = 0.5 * (sa + sb);
    } else if (std::abs(sc - s_new) < 0.5 * tol) {
      // Converged to within the tolerance of the latest end: a point just inside it closes the
      // bracket (the root lies between them) in one more correction.
      sc = s_new == sa ? std::min(sa + 0.5 * tol, sa + 0.5 * width)
                       : std::max(sb - 0.5 * tol, sb - 0.5 * width);
    }
    BranchPoint qc;
    MatrixXd jc;
    // The chord corrector starts from the Jacobian of the bracket's end nearer the new point.
    if (!PointAt(k, p1, s1, sc, sc - sa <= sb - sc ? ja : jb, branch_point, &qc, &jc)) {
      sc = 0.5 * (sa + sb);
      if (!PointAt(k, p1, s1, sc, sc - sa <= sb - sc ? ja : jb, branch_point, &qc, &jc)) {
        located = false;
        break;
      }
    }
    const double fc = TestValue(type, e_.Tests(qc));
    step_before = last_step;
    last_step = std::abs(sc - s_new);
    s_old = s_new;
    f_old = f_new;
    s_new = sc;
    f_new = fc;
    if (fc == 0) {
      sa = sb = sc;
      qa = qb = qc;
      ja = jb = jc;
      fa = fb = 0;
      break;
    }
    if (fc * fb > 0) {
      sb = sc;
      fb = fc;
      qb = std::move(qc);
      jb = std::move(jc);
    } else {
      sa = sc;
      fa = fc;
      qa = std::move(qc);
      ja = std::move(jc);
    }
  }
  if (located && sb - sa > o_.bifurcation_tolerance && fa != 0) located = false;
  const BranchPoint& best = std::abs(fa) <= std::abs(fb) ? qa : qb;
  const double sbest = std::abs(fa) <= std::abs(fb) ? sa : sb;
  if (located) {
    bif.parameter = best.parameter;
    bif.x = best.x;
    bif.data = best.data;
    bif.multipliers = best.multipliers;
    bif.arclength = pk.arclength + sbest;
  } else {
    // Detected only: linear interpolation of the test function between the points.
    // (Clamped: with two real multipliers crossing -1 in one step the test values need not
    // change sign.)
    const double f = fa / (fa - fb);
    const double sc = std::isfinite(f) && f >= 0 && f <= 1 ? sa + f * (sb - sa) : 0.5 * (sa + sb);
    bif.parameter = qa.parameter + (sc - sa) / (sb - sa) * (qb.parameter - qa.parameter);
    const double g = (sc - sa) / (sb - sa);
    bif.x = qa.x + g * (qb.x - qa.x);
    bif.data.state = qa.data.state + g * (qb.data.state - qa.data.state);
    bif.data.outputs = qa.data.outputs + g * (qb.data.outputs - qa.data.outputs);
    bif.multipliers = best.multipliers;
    bif.arclength = pk.arclength + sc;
  }
  bif.parameter_low = std::min(qa.parameter, qb.parameter);
  bif.parameter_high = std::max(qa.parameter, qb.parameter);
  bif.located = located;
  bif.index = (bif.arclength - pk.arclength) <= 0.5 * s1 ? k : k + 1;
  r_.branch.bifurcations.push_back(std::move(bif));
}

}  // namespace hybridgait::continuation_internal
