#include "hybridgait/optimize/box_bfgs.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

namespace hybridgait {

namespace {

// Armijo's sufficient decrease, as a fraction of the first-order prediction.
constexpr double kArmijo = 1e-4;

// The BFGS update of the inverse Hessian approximation h by the step s and gradient change y,
// skipped where the curvature s.y is not positive (the box or a kink of f); the first update
// scales h to y's curvature first (Nocedal and Wright, eq. 6.20).
void UpdateInverseHessian(const Eigen::VectorXd& s, const Eigen::VectorXd& y, bool* scaled,
                          Eigen::MatrixXd* h) {
  const double sy = s.dot(y);
  if (!(sy > 1e-12 * s.norm() * y.norm())) return;
  if (!*scaled) {
    *h *= sy / y.squaredNorm();
    *scaled = true;
  }
  const Eigen::Index n = s.size();
  const double rho = 1 / sy;
  const Eigen::MatrixXd left = Eigen::MatrixXd::Identity(n, n) - rho * s * y.transpose();
  *h = left * *h * left.transpose() + rho * s * s.transpose();
}

}  // namespace

BoxBfgsResult MinimizeBoxBfgs(const BoxValue& value, const BoxGradient& gradient,
                              const Eigen::VectorXd& x0, const Eigen::VectorXd& lo,
                              const Eigen::VectorXd& hi, const BoxBfgsOptions& options) {
  const Eigen::Index n = x0.size();
  BoxBfgsResult r;
  Eigen::VectorXd x = x0.cwiseMax(lo).cwiseMin(hi);
  r.x = x;
  double f = 0;
  ++r.evaluations;
  Eigen::VectorXd g(n);
  if (!value(x, &f) || !std::isfinite(f)) {
    r.failed = 1;
    return r;
  }
  r.f = f;
  if (!gradient(x, &g) || !g.allFinite()) return r;

  Eigen::MatrixXd h = Eigen::MatrixXd::Identity(n, n);
  bool scaled = false;
  double radius = options.initial_radius;
  Eigen::VectorXd d(n), pg(n), xt(n), gt(n);
  while (true) {
    // The variables on a bound that the gradient pushes outward stay there.
    std::vector<bool> fixed(static_cast<size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) {
      fixed[static_cast<size_t>(i)] = (x[i] <= lo[i] && g[i] > 0) || (x[i] >= hi[i] && g[i] < 0);
      pg[i] = fixed[static_cast<size_t>(i)] ? 0 : g[i];
    }
    if (pg.lpNorm<Eigen::Infinity>() <= options.gtol) {
      r.stop = BoxBfgsStop::kGradient;
      return r;
    }
    d = -(h * pg);
    for (Eigen::Index i = 0; i < n; ++i) {
      if (fixed[static_cast<size_t>(i)]) d[i] = 0;
    }
    if (!(d.dot(pg) < 0)) {
      // Not a descent direction (the restriction to the free variables spoilt it): start the
      // curvature again from steepest descent.
      h.setIdentity();
      scaled = false;
      d = -pg;
    }
    const double length = d.lpNorm<Eigen::Infinity>();
    const bool bounded = length > radius;
    if (bounded) d *= radius / length;

    // The line search: halve at a point without a value, interpolate where f falls too little.
    double alpha = 1, ft = 0;
    bool failure = false;
    while (true) {
      xt = (x + alpha * d).cwiseMax(lo).cwiseMin(hi);
      const Eigen::VectorXd s = xt - x;
      if (s.lpNorm<Eigen::Infinity>() <=
          options.xtol_rel * std::max(x.lpNorm<Eigen::Infinity>(), 1.0)) {
        r.stop = BoxBfgsStop::kXtol;
        return r;
      }
      if (r.evaluations >= options.max_evaluations) {
        r.stop = BoxBfgsStop::kMaxEvaluations;
        return r;
      }
      ++r.evaluations;
      const double slope = g.dot(s);
      if (!value(xt, &ft) || !std::isfinite(ft)) {
        ++r.failed;
        failure = true;
        alpha *= 0.5;
        continue;
      }
      if (ft <= f + kArmijo * slope) {
        if (gradient(xt, &gt) && gt.allFinite()) break;
        ++r.failed;  // a value without a gradient: as a point without a value
        failure = true;
        alpha *= 0.5;
        continue;
      }
      // The minimum of the quadratic through f, the slope and ft, within [0.1, 0.5] of the step.
      const double curvature = 2 * (ft - f - slope);
      alpha *= std::clamp(curvature > 0 ? -slope / curvature : 0.5, 0.1, 0.5);
    }

    const Eigen::VectorXd s = xt - x, y = gt - g;
    const double step = s.lpNorm<Eigen::Infinity>();
    if (failure) {
      // The edge lies within twice this step: later steps stay within the region found.
      radius = step;
    } else if (alpha == 1 && bounded) {
      radius = std::min(2 * radius, options.max_radius);
    }
    UpdateInverseHessian(s, y, &scaled, &h);
    const double fall = f - ft;
    x = xt;
    f = ft;
    g = gt;
    ++r.iterations;
    r.x = x;
    r.f = f;
    if (!failure && fall <= options.ftol_rel * std::max(std::abs(f), 1e-300)) {
      r.stop = BoxBfgsStop::kFtol;
      return r;
    }
    if (step <= options.xtol_rel * std::max(x.lpNorm<Eigen::Infinity>(), 1.0)) {
      r.stop = BoxBfgsStop::kXtol;
      return r;
    }
  }
}

}  // namespace hybridgait
