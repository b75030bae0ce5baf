// The continuation engine in the scaled space: residuals, Jacobians (the problem's or finite
// differences), tangents, branch points with their multipliers and outputs, test functions.
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include <Eigen/Dense>

#include "continuation_engine.h"
#include "hybridgait/core/errors.h"

namespace hybridgait::continuation_internal {

// F at u; lambda is `pinned` if given (so that a point corrected with lambda fixed carries that
// value bit for bit), else u(n) / w.
bool Engine::EvalF(const VectorXd& u, const double* pinned, VectorXd* f) {
  ++c_->residual_evaluations;
  f->resize(n_);
  const double lambda = pinned != nullptr ? *pinned : Lambda(u);
  if (problem_.Residual(u.head(n_), lambda, f) != EvalStatus::kOk) return false;
  return f->size() == n_ && f->allFinite();
}

// Jacobian of F w.r.t. the scaled u (n x (n+1)); exact from the problem if it has one, else by
// finite differences (f0 = F(u) is used by forward differences).
bool Engine::EvalJ(const VectorXd& u, const double* pinned, const VectorXd& f0, MatrixXd* jac) {
  ++c_->jacobian_evaluations;
  jac->resize(n_, n_ + 1);
  const double lambda = pinned != nullptr ? *pinned : Lambda(u);
  const EvalStatus s = problem_.Jacobian(u.head(n_), lambda, jac);
  differenced_jacobian_ = s == EvalStatus::kNotProvided;
  if (s == EvalStatus::kOk) {
    if (jac->rows() != n_ || jac->cols() != n_ + 1 || !jac->allFinite()) return false;
    jac->col(n_) /= w_;
    return true;
  }
  if (s == EvalStatus::kFailed) return false;
  VectorXd up = u, fp(n_), fm(n_);
  for (int j = 0; j <= n_; ++j) {
    const double h = o_.fd_step * std::max(1.0, std::abs(u(j)));
    // With a pinned lambda, perturb around the pinned value (the derivative is the same).
    up = u;
    up(j) = u(j) + h;
    const bool okp = EvalF(up, j == n_ ? nullptr : pinned, &fp);
    if (o_.fd_scheme == FiniteDifferenceScheme::kForward && okp) {
      jac->col(j) = (fp - f0) / h;
      continue;
    }
    up(j) = u(j) - h;
    const bool okm = EvalF(up, j == n_ ? nullptr : pinned, &fm);
    if (okp && okm) {
      jac->col(j) = (fp - fm) / (2 * h);
    } else if (okp) {
      jac->col(j) = (fp - f0) / h;
    } else if (okm) {
      jac->col(j) = (f0 - fm) / h;  // one-sided where the other side cannot be evaluated
    } else {
      return false;
    }
  }
  return true;
}

// Unit null vector of jac (n x (n+1)), oriented so that t . orient >= 0. False if jac does not
// have full rank n (then the tangent is not unique: a branch point or a singular problem).
bool Engine::Tangent(const MatrixXd& jac, const VectorXd& orient, VectorXd* t) {
  const Eigen::Index n = jac.rows();
  Eigen::ColPivHouseholderQR<MatrixXd> qr(jac.transpose());
  qr.setThreshold(1e-13);
  if (qr.rank() < n) return false;
  MatrixXd q = qr.householderQ();
  *t = q.col(n);
  t->normalize();
  if (t->dot(orient) < 0) *t = -*t;
  return t->allFinite();
}

// A branch point at the corrected u: Jacobian, tangent oriented along `orient`, multipliers,
// described data. False (with *why) if the Jacobian has no unique null vector.
bool Engine::MakePoint(const Correction& c, const double* pinned, const VectorXd& orient,
                       BranchPoint* p, MatrixXd* jac, std::string* why) {
  if (c.jacobian.rows() == n_ && c.jacobian.cols() == n_ + 1) {
    *jac = c.jacobian;
  } else if (!EvalJ(c.u, pinned, c.f, jac)) {
    *why = "the Jacobian cannot be evaluated at " + Where(c.u, pinned);
    return false;
  }
  VectorXd t;
  if (!Tangent(*jac, orient, &t)) {
    *why = "the Jacobian [F_x, F_lambda] is rank deficient at " + Where(c.u, pinned) +
           " (branch point or singular problem)";
    return false;
  }
  p->parameter = pinned != nullptr ? *pinned : Lambda(c.u);
  p->x = c.u.head(n_);
  p->tangent = t;
  p->corrector_iterations = c.iterations;
  p->residual_norm = c.residual;
  MatrixXd unscaled = *jac;
  unscaled.col(n_) *= w_;
  Eigen::VectorXcd mu;
  p->has_multipliers =
      problem_.Multipliers(p->x, p->parameter, unscaled, &mu) == EvalStatus::kOk && mu.allFinite();
  if (p->has_multipliers) {
    std::sort(mu.data(), mu.data() + mu.size(),
              [](const std::complex<double>& l, const std::complex<double>& r) {
                if (std::abs(l) != std::abs(r)) return std::abs(l) > std::abs(r);
                return l.imag() > r.imag();
              });
    p->multipliers = mu;
    p->stable = mu.size() == 0 || mu.cwiseAbs().maxCoeff() < 1;
  } else {
    p->multipliers.resize(0);
    p->stable = false;
  }
  if (problem_.Describe(p->x, p->parameter, &p->data) != EvalStatus::kOk) {
    p->data.state = p->x;
    p->data.outputs.setConstant(num_outputs_, std::numeric_limits<double>::quiet_NaN());
  }
  return true;
}

TestValues Engine::Tests(const BranchPoint& p) const {
  TestValues v;
  v.fold = p.tangent(n_);
  v.has_mu = p.has_multipliers && p.multipliers.size() > 0;
  if (!v.has_mu) return v;
  std::complex<double> pd = 1, ns = 1, bp = 1;
  const Eigen::VectorXcd& mu = p.multipliers;
  for (Eigen::Index i = 0; i < mu.size(); ++i) {
    pd *= 1.0 + mu(i);
    bp *= mu(i) - 1.0;
    for (Eigen::Index j = i + 1; j < mu.size(); ++j) ns *= mu(i) * mu(j) - 1.0;
    const bool is_complex = std::abs(mu(i).imag()) > o_.complex_tolerance;
    if (!is_complex && mu(i).real() < -1) ++v.real_below_minus_one;
    if (is_complex && std::abs(mu(i)) > 1) ++v.complex_outside;
  }
  v.pd = pd.real();
  v.ns = ns.real();
  v.bp = bp.real();
  return v;
}

std::string Engine::Where(const VectorXd& u, const double* pinned) const {
  return problem_.ParameterName() + " = " +
         NumberForMessage(pinned != nullptr ? *pinned : Lambda(u));
}

}  // namespace hybridgait::continuation_internal
