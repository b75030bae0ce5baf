// Branch switching at period doublings and branch points, and the normal-form coefficients of
// period doublings and folds (branch_switching.h).
#include "hybridgait/continuation/branch_switching.h"

#include <algorithm>
#include <cmath>
#include <complex>

#include <Eigen/Dense>

#include "continuation_engine.h"
#include "hybridgait/core/errors.h"

namespace hybridgait {

namespace {

using continuation_internal::Correction;
using continuation_internal::Engine;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// A multiplier this close to its critical value (-1 or +1) is the critical one at a located
// bifurcation (the location is far tighter; the Jacobian may come from finite differences).
constexpr double kCriticalMultiplierTolerance = 1e-3;

// F and its Jacobian with respect to the scaled u at (x, lambda) on `e`'s problem.
bool JacobianAt(Engine& e, const VectorXd& x, double lambda, MatrixXd* jac) {
  const VectorXd u = e.Scaled(x, lambda);
  VectorXd f;
  return e.EvalF(u, &lambda, &f) && e.EvalJ(u, &lambda, f, jac);
}

// The real eigenvector of `a` for its eigenvalue nearest `target` (unit length), and that
// eigenvalue; false if none is real and within kCriticalMultiplierTolerance of the target.
bool CriticalEigenvector(const MatrixXd& a, double target, VectorXd* v, std::complex<double>* mu) {
  Eigen::EigenSolver<MatrixXd> es(a);
  if (es.info() != Eigen::Success) return false;
  Eigen::Index best = -1;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    if (best < 0 || std::abs(es.eigenvalues()(i) - target) <
                        std::abs(es.eigenvalues()(best) - target)) {
      best = i;
    }
  }
  if (best < 0) return false;
  *mu = es.eigenvalues()(best);
  if (std::abs(*mu - target) > kCriticalMultiplierTolerance) return false;
  *v = es.eigenvectors().col(best).real();
  if (!(v->norm() > 0)) return false;
  v->normalize();
  return v->allFinite();
}

// Unit vector along `d` with its component along the unit vector t removed.
VectorXd OrthogonalTo(const VectorXd& d, const VectorXd& t) {
  VectorXd r = d - d.dot(t) * t;
  return r / r.norm();
}

std::string Where(const std::string& param, double lambda) {
  return param + " = " + NumberForMessage(lambda, 12);
}

int Sign(double v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }

// JacobianAt at the bifurcation b; false with *message naming it (`what`, e.g. "the period
// doubling ", goes before its parameter value) where the Jacobian cannot be evaluated.
bool JacobianAtBifurcation(Engine& e, const Bifurcation& b, const std::string& what,
                           const std::string& param, MatrixXd* jac, std::string* message) {
  if (JacobianAt(e, b.x, b.parameter, jac)) return true;
  *message = "the Jacobian cannot be evaluated at " + what + Where(param, b.parameter);
  return false;
}

// Corrects onto `e`'s problem from u0 + a d with the condition d . (u - u0) = a, for a from
// `switching.amplitude` down to its minimum; `along` is the new branch's unit direction at u0;
// `accept` says whether a corrected u is a new branch point (else *why says why not). The first
// accepted u, or false with *why. Each correction is a chord one from the Jacobian at its
// predicted point (at u0 itself, a bifurcation, the bordered Jacobian is singular).
template <typename Accept>
bool CorrectAlong(Engine& e, const VectorXd& u0, const VectorXd& d, const VectorXd& along,
                  const BranchSwitchOptions& switching, const Accept& accept, BranchStart* start,
                  std::string* why) {
  MatrixXd jac;
  VectorXd f;
  for (double a = switching.amplitude; a >= switching.min_amplitude * (1 - 1e-12); a *= 0.5) {
    const VectorXd guess = u0 + a * d;
    const bool have_jacobian = e.EvalF(guess, nullptr, &f) && e.EvalJ(guess, nullptr, f, &jac);
    const Correction c =
        e.Correct(guess, d, d.dot(u0) + a, nullptr, have_jacobian ? &jac : nullptr);
    if (!c.ok) {
      *why = "no correction at amplitude " + NumberForMessage(a) + ": " + c.why;
      continue;
    }
    // Near the bifurcation the new branch is u0 + eta e + O(eta^2), e its direction there: a
    // corrected point far off that line (a steep pitchfork's parabola, or another branch) is
    // taken again at a smaller amplitude.
    const VectorXd du = c.u - u0;
    const double off = (du - du.dot(along) * along).norm();
    if (off > 0.25 * a) {
      *why = "the correction at amplitude " + NumberForMessage(a) + " moved " +
             NumberForMessage(off) + " from its prediction";
      continue;
    }
    if (!accept(c, a, why)) continue;
    const int n = e.n();
    start->x = c.u.head(n);
    start->parameter = e.Lambda(c.u);
    start->direction = (c.u - u0).normalized();
    start->side = Sign(start->parameter - e.Lambda(u0));
    start->amplitude = a;
    return true;
  }
  return false;
}

// The direction of the second branch through a branch point u0 (scaled space), from the
// algebraic bifurcation equation on the null space {t1, t2} of [F_x, F_lambda] (t1 the old
// branch's tangent, psi the left null vector): the directions a t1 + b t2 with
// psi . F_uu[a t1 + b t2]^2 = 0 are the branches' tangents (Keller, "Lectures on numerical methods
// in bifurcation problems", 1987, ch. 5); t1 is one root, the other is the second branch's. The
// second derivatives are central differences of F along the directions. At a symmetric pitchfork
// this is the critical eigenvector with no parameter component; t2 (orthogonal to t1) where the
// equation has no second real root or F cannot be evaluated.
VectorXd SecondBranchDirection(Engine& e, const VectorXd& u0, const VectorXd& psi,
                               const VectorXd& t1, const VectorXd& t2,
                               const BranchSwitchOptions& switching) {
  const int n = e.n();
  // A tenth of the normal forms' step: the null directions have a parameter component, along
  // which a gait may not survive the normal forms' step.
  const double h = 0.1 * switching.normal_form_step * std::max(1.0, u0.head(n).cwiseAbs().maxCoeff());
  VectorXd f0, fp, fm;
  if (!e.EvalF(u0, nullptr, &f0)) return t2;
  bool ok = true;
  // psi . F_uu[v, v]
  const auto second = [&](const VectorXd& v) {
    if (!e.EvalF(u0 + h * v, nullptr, &fp) || !e.EvalF(u0 - h * v, nullptr, &fm)) {
      ok = false;
      return 0.0;
    }
    return psi.dot(fp - 2 * f0 + fm) / (h * h);
  };
  const double a11 = second(t1), a22 = second(t2);
  const double a12 = (second(t1 + t2) - second(t1 - t2)) / 4;
  if (!ok) return t2;
  // a11 r^2 + 2 a12 r + a22 = 0 in r = a / b: t1 is the root at infinity (a11 = 0 on the old
  // branch, up to the differences' error), the second branch the finite root nearest it.
  const double disc = a12 * a12 - a11 * a22;
  if (!(disc >= 0)) return t2;
  const double den = a12 + std::copysign(std::sqrt(disc), a12);
  if (!(std::abs(den) > 0)) return t2;
  const double r = -a22 / den;
  if (!std::isfinite(r)) return t2;
  return (r * t1 + t2).normalized();
}

// The options valid, and `f` a located bifurcation of `type`; else InvalidArgument.
void CheckSwitch(BifurcationType type, const Bifurcation& f, const std::string& param,
                 const ContinuationOptions& options, const BranchSwitchOptions& switching) {
  std::string why;
  if (!switching.IsValid(&why)) throw InvalidArgument(why);
  if (!options.IsValid(&why)) throw InvalidArgument(why);
  const std::string name = type == BifurcationType::kPeriodDoubling ? "period doubling" : "branch point";
  Require(f.type == type, "no " + name + " to switch at: the bifurcation at " +
                              Where(param, f.parameter) + " is a " + ToString(f.type) +
                              "; give a " + name);
  Require(f.located, "the " + name + " at " + Where(param, f.parameter) +
                         " was detected but not located; locate it before switching");
}

}  // namespace

bool BranchSwitchOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(amplitude > 0) || !std::isfinite(amplitude)) {
    return fail("BranchSwitchOptions::amplitude = " + NumberForMessage(amplitude) +
                " is invalid; give a finite value > 0");
  }
  if (!(min_amplitude > 0) || !(min_amplitude <= amplitude)) {
    return fail("BranchSwitchOptions::min_amplitude = " + NumberForMessage(min_amplitude) +
                " is invalid; give a value in (0, amplitude]");
  }
  if (!(normal_form_step > 0) || !(normal_form_step < 1)) {
    return fail("BranchSwitchOptions::normal_form_step = " + NumberForMessage(normal_form_step) +
                " is invalid; give a value in (0, 1)");
  }
  return true;
}

BranchSwitch SwitchAtPeriodDoubling(ContinuationProblem& parent, ContinuationProblem& doubled,
                                    const Bifurcation& pd, const ContinuationOptions& options,
                                    const BranchSwitchOptions& switching) {
  std::string why;
  const std::string param = parent.ParameterName();
  CheckSwitch(BifurcationType::kPeriodDoubling, pd, param, options, switching);
  const int n = parent.dimension();
  Require(doubled.dimension() == n && pd.x.size() == n,
          "SwitchAtPeriodDoubling: the doubled problem has " + std::to_string(doubled.dimension()) +
              " unknowns, the parent " + std::to_string(n) + "; give the same map applied twice");
  BranchSwitch out;
  ContinuationCounters counters;
  Engine e(parent, options, &counters);
  MatrixXd jac;
  if (!JacobianAtBifurcation(e, pd, "the period doubling ", param, &jac, &out.message)) return out;
  MatrixXd a = jac.leftCols(n);
  a.diagonal().array() += 1.0;
  VectorXd q;
  std::complex<double> mu;
  Require(CriticalEigenvector(a, -1.0, &q, &mu),
          "no multiplier -1 at " + Where(param, pd.parameter) +
              " (the point is not a period doubling); give a located period doubling");
  // The period-1 branch's tangent: the period-2 branch leaves orthogonally to it in the null
  // space of the doubled map's Jacobian, which holds both.
  VectorXd t1;
  VectorXd orient = VectorXd::Zero(n + 1);
  orient(n) = 1;
  if (!Engine::Tangent(jac, orient, &t1)) {
    out.message = "the period-1 branch has no unique tangent at " + Where(param, pd.parameter);
    return out;
  }
  VectorXd qn = VectorXd::Zero(n + 1);
  qn.head(n) = q;
  const VectorXd d = OrthogonalTo(qn, t1);
  const VectorXd u0 = e.Scaled(pd.x, pd.parameter);
  Engine e2(doubled, options, &counters);
  VectorXd f1;
  const auto accept = [&](const Correction& c, double amp, std::string* reason) {
    // A fixed point of the doubled map that is not one of the map itself.
    if (!e.EvalF(c.u, nullptr, &f1)) {
      *reason = "the map cannot be evaluated at the corrected point (amplitude " +
                NumberForMessage(amp) + ")";
      return false;
    }
    if (f1.cwiseAbs().maxCoeff() <= 100 * options.residual_tolerance) {
      *reason = "the correction at amplitude " + NumberForMessage(amp) +
                " returned to the period-1 branch";
      return false;
    }
    return true;
  };
  BranchStart start;
  if (!CorrectAlong(e2, u0, d, qn, switching, accept, &start, &why)) {
    out.message = "no period-2 branch found at the period doubling " + Where(param, pd.parameter) +
                  ": " + why;
    return out;
  }
  out.ok = true;
  out.starts.push_back(std::move(start));
  return out;
}

BranchSwitch SwitchAtBranchPoint(ContinuationProblem& problem, const Branch& branch,
                                 const Bifurcation& bp, const ContinuationOptions& options,
                                 const BranchSwitchOptions& switching) {
  std::string why;
  const std::string param = problem.ParameterName();
  CheckSwitch(BifurcationType::kBranchPoint, bp, param, options, switching);
  const int n = problem.dimension();
  Require(bp.x.size() == n && bp.index >= 0 &&
              static_cast<size_t>(bp.index) < branch.points.size(),
          "SwitchAtBranchPoint: the branch point does not belong to the branch given");
  BranchSwitch out;
  ContinuationCounters counters;
  Engine e(problem, options, &counters);
  MatrixXd jac;
  if (!JacobianAtBifurcation(e, bp, "the branch point ", param, &jac, &out.message)) return out;
  // The null space: the two right singular vectors of the smallest singular values.
  Eigen::JacobiSVD<MatrixXd> svd(jac, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const MatrixXd& v = svd.matrixV();
  const VectorXd& sv = svd.singularValues();
  Require(n < 1 || sv(n - 1) <= 1e-3 * std::max(1.0, sv(0)),
          "no branch point at " + Where(param, bp.parameter) +
              ": the Jacobian [F_x, F_lambda] has full rank there (smallest singular value " +
              NumberForMessage(sv(n - 1)) + "); give a located branch point");
  MatrixXd null(n + 1, 2);
  null.col(0) = v.col(n);
  null.col(1) = v.col(n - 1);
  // The old branch's tangent, from its nearest point, projected onto the null space.
  const Eigen::Vector2d c = null.transpose() * branch.points[static_cast<size_t>(bp.index)].tangent;
  Require(c.norm() > 0, "SwitchAtBranchPoint: the branch's tangent is not in the null space");
  const VectorXd t1 = (null * c).normalized();
  const VectorXd t2 = (null * Eigen::Vector2d(-c(1), c(0))).normalized();
  const VectorXd u0 = e.Scaled(bp.x, bp.parameter);
  // The second branch's direction in the null space, from the algebraic bifurcation equation.
  const VectorXd psi = n > 0 ? VectorXd(svd.matrixU().col(n - 1)) : VectorXd();
  const VectorXd d = n > 0 ? SecondBranchDirection(e, u0, psi, t1, t2, switching) : t2;
  const double across = (d - d.dot(t1) * t1).norm();  // the part of d off the old branch
  for (int sign : {+1, -1}) {
    const auto accept = [&](const Correction& cr, double amp, std::string* reason) {
      const VectorXd du = cr.u - u0;
      const double off = (du - du.dot(t1) * t1).norm();
      if (off < 0.5 * amp * across) {
        *reason = "the correction at amplitude " + NumberForMessage(amp) +
                  " returned to the old branch";
        return false;
      }
      return true;
    };
    BranchStart start;
    if (CorrectAlong(e, u0, sign * d, sign * d, switching, accept, &start, &why)) {
      out.starts.push_back(std::move(start));
    }
  }
  out.ok = !out.starts.empty();
  if (!out.ok) {
    out.message = "no second branch found at the branch point " + Where(param, bp.parameter) +
                  ": " + why;
  }
  return out;
}

namespace {

// ComputeNormalForm with the differences' step of `switching`; *unevaluable is set if the map
// could not be evaluated at a displaced point (the step left the region where the gait exists).
NormalForm NormalFormAtStep(ContinuationProblem& problem, const Bifurcation& bif,
                            const ContinuationOptions& options,
                            const BranchSwitchOptions& switching, bool* unevaluable) {
  *unevaluable = false;
  NormalForm nf;
  const bool flip = bif.type == BifurcationType::kPeriodDoubling;
  if (!flip && bif.type != BifurcationType::kFold) {
    nf.ok = true;
    return nf;
  }
  const std::string param = problem.ParameterName();
  Require(bif.located, "the " + std::string(ToString(bif.type)) + " at " +
                           Where(param, bif.parameter) +
                           " was detected but not located; locate it first");
  const int n = problem.dimension();
  Require(bif.x.size() == n, "ComputeNormalForm: the bifurcation's point has " +
                                 std::to_string(bif.x.size()) + " unknowns, the problem " +
                                 std::to_string(n));
  ContinuationCounters counters;
  Engine e(problem, options, &counters);
  MatrixXd jac;
  const double lambda = bif.parameter;
  const VectorXd& x = bif.x;
  if (!JacobianAtBifurcation(e, bif, "", param, &jac, &nf.message)) return nf;
  const MatrixXd fx = jac.leftCols(n);
  const VectorXd f_lambda = jac.col(n) * e.w();
  MatrixXd a = fx;
  a.diagonal().array() += 1.0;
  const double target = flip ? -1.0 : 1.0;
  std::complex<double> mu, mu_left;
  if (!CriticalEigenvector(a, target, &nf.q, &mu) ||
      !CriticalEigenvector(a.transpose(), target, &nf.p, &mu_left)) {
    nf.message = "no simple real multiplier " + NumberForMessage(target) + " at " +
                 Where(param, lambda);
    return nf;
  }
  const double pq = nf.p.dot(nf.q);
  if (!(std::abs(pq) > 1e-8)) {
    nf.message = "the multiplier " + NumberForMessage(target) + " at " + Where(param, lambda) +
                 " is not simple (left and right eigenvectors orthogonal)";
    return nf;
  }
  nf.p /= pq;

  // Central differences of F (whose second and third derivatives are P's) at lambda.
  const double h = switching.normal_form_step * std::max(1.0, x.cwiseAbs().maxCoeff());
  VectorXd r(n);
  bool ok = true;
  const auto f = [&](const VectorXd& y, double l) {
    if (problem.Residual(y, l, &r) != EvalStatus::kOk || !r.allFinite()) ok = false;
    return VectorXd(r);
  };
  const VectorXd& q = nf.q;
  const VectorXd f0 = f(x, lambda);
  const VectorXd fp = f(x + h * q, lambda), fm = f(x - h * q, lambda);
  const VectorXd bqq = (fp - 2 * f0 + fm) / (h * h);
  if (!flip) {
    if (!ok) {
      *unevaluable = true;
      nf.message = "the map cannot be evaluated near the fold at " + Where(param, lambda);
      return nf;
    }
    nf.coefficient = 0.5 * nf.p.dot(bqq);
    nf.multiplier_slope = nf.p.dot(f_lambda);
    nf.parameter_curvature = -nf.coefficient / nf.multiplier_slope;
    nf.side = Sign(nf.parameter_curvature);
    nf.ok = std::isfinite(nf.coefficient) && std::isfinite(nf.parameter_curvature);
    if (!nf.ok) nf.message = "the fold's coefficient is not finite at " + Where(param, lambda);
    return nf;
  }
  const VectorXd f2p = f(x + 2 * h * q, lambda), f2m = f(x - 2 * h * q, lambda);
  const VectorXd cqqq = (f2p - 2 * fp + 2 * fm - f2m) / (2 * h * h * h);
  // (I - A)^{-1} B(q, q) = -F_x^{-1} B(q, q).
  const VectorXd s = -fx.partialPivLu().solve(bqq);
  const double s_norm = s.norm();
  VectorXd bqs = VectorXd::Zero(n);
  if (s_norm > 0) {
    const VectorXd sh = s / s_norm;
    bqs = (f(x + h * q + h * sh, lambda) - f(x + h * q - h * sh, lambda) -
           f(x - h * q + h * sh, lambda) + f(x - h * q - h * sh, lambda)) /
          (4 * h * h) * s_norm;
  }
  // The critical multiplier's slope along the branch: mu' = p^T (dA/dlambda along the branch) q,
  // with the branch's slope x_lambda = -F_x^{-1} F_lambda, by a mixed central difference.
  const VectorXd x_lambda = -fx.partialPivLu().solve(f_lambda);
  const double dl = options.fd_step * std::max(1.0, std::abs(lambda)) * 100;
  const VectorXd xp = x + dl * x_lambda, xm = x - dl * x_lambda;
  const VectorXd dfdq =
      (f(xp + h * q, lambda + dl) - f(xp - h * q, lambda + dl) - f(xm + h * q, lambda - dl) +
       f(xm - h * q, lambda - dl)) /
      (4 * dl * h);
  if (!ok) {
    *unevaluable = true;
    nf.message = "the map cannot be evaluated near the period doubling at " + Where(param, lambda);
    return nf;
  }
  const double cubic = nf.p.dot(cqqq) / 6, quadratic = 0.5 * nf.p.dot(bqs);
  nf.coefficient = cubic + quadratic;
  nf.multiplier_slope = nf.p.dot(dfdq);
  nf.parameter_curvature = -nf.coefficient / nf.multiplier_slope;
  if (!std::isfinite(nf.coefficient) || !std::isfinite(nf.multiplier_slope)) {
    nf.message = "the period doubling's coefficient is not finite at " + Where(param, lambda);
    return nf;
  }
  nf.ok = true;
  // Cancellation down to the differences' accuracy: no sign to trust.
  if (std::abs(nf.coefficient) <= 1e-4 * (std::abs(cubic) + std::abs(quadratic))) {
    nf.criticality = Criticality::kDegenerate;
    return nf;
  }
  nf.criticality = nf.coefficient > 0 ? Criticality::kSupercritical : Criticality::kSubcritical;
  nf.side = Sign(nf.parameter_curvature);
  return nf;
}

}  // namespace

NormalForm ComputeNormalForm(ContinuationProblem& problem, const Bifurcation& bif,
                             const ContinuationOptions& options,
                             const BranchSwitchOptions& switching) {
  std::string why;
  if (!switching.IsValid(&why)) throw InvalidArgument(why);
  if (!options.IsValid(&why)) throw InvalidArgument(why);
  // A map of many strides may not survive the step (a walker that falls): up to two retries, a
  // quarter of the step each (the third differences' rounding error grows as the step cubed).
  BranchSwitchOptions s = switching;
  bool unevaluable = false;
  NormalForm nf = NormalFormAtStep(problem, bif, options, s, &unevaluable);
  for (int retry = 0; retry < 2 && unevaluable; ++retry) {
    s.normal_form_step /= 4;
    nf = NormalFormAtStep(problem, bif, options, s, &unevaluable);
  }
  return nf;
}

}  // namespace hybridgait
