// Correctors onto the branch: Newton on the bordered system (dense LU), or Ceres on the same n+1
// equations.
#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Dense>
#include <ceres/ceres.h>

#include "continuation_engine.h"
#include "hybridgait/core/errors.h"

namespace hybridgait::continuation_internal {

namespace {

// Ceres on the same n+1 equations: a trust region also rejects steps into regions where F
// cannot be evaluated (the cost function returns false) instead of failing there.
class BorderedCost : public ceres::CostFunction {
 public:
  BorderedCost(Engine* engine, const VectorXd& a, double b, const double* pinned)
      : engine_(engine), a_(a), b_(b), pinned_(pinned) {
    set_num_residuals(engine->n() + 1);
    mutable_parameter_block_sizes()->push_back(engine->n() + 1);
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int n = engine_->n();
    VectorXd u = Eigen::Map<const VectorXd>(parameters[0], n + 1);
    if (pinned_ != nullptr) u(n) = engine_->w() * *pinned_;
    VectorXd f;
    if (!engine_->EvalF(u, pinned_, &f)) return false;
    Eigen::Map<VectorXd> r(residuals, n + 1);
    r.head(n) = f;
    r(n) = a_.dot(u) - b_;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      MatrixXd jac;
      if (!engine_->EvalJ(u, pinned_, f, &jac)) return false;
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> out(
          jacobians[0], n + 1, n + 1);
      out.topRows(n) = jac;
      out.row(n) = a_.transpose();
    }
    return true;
  }

 private:
  Engine* engine_;
  VectorXd a_;
  double b_;
  const double* pinned_;
};

// Stops Ceres as soon as the residual is below the tolerance (in the 2-norm, which bounds the
// max norm used by the Newton corrector).
class ToleranceCallback : public ceres::IterationCallback {
 public:
  explicit ToleranceCallback(double tol) : tol_(tol) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    return std::sqrt(2 * s.cost) <= tol_ ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                                         : ceres::SOLVER_CONTINUE;
  }

 private:
  double tol_;
};

}  // namespace

// Corrects `guess` onto F(u) = 0, a . u = b. `nearby_jacobian`, if given, is a Jacobian at a
// nearby point for the chord iteration of CorrectNewton.
Correction Engine::Correct(const VectorXd& guess, const VectorXd& a, double b, const double* pinned,
                           const MatrixXd* nearby_jacobian) {
  return o_.corrector == CorrectorMethod::kCeres
             ? CorrectCeres(guess, a, b, pinned)
             : CorrectNewton(guess, a, b, pinned, nearby_jacobian);
}

// Newton on the bordered system. With `nearby_jacobian` (a Jacobian at a nearby point: the
// previous point of the branch, or the nearest point of a location's bracket) and a Jacobian
// taken by differences, the iteration is a chord one (Newton-Shamanskii): every iteration solves
// with that Jacobian, factored once, and
// costs one residual; only when an iteration fails to contract the residual by
// kChordContraction is a fresh Jacobian taken at the best iterate so far, and the chord goes on
// with it. The point's own Jacobian (its stability, tangent and test functions) is always the
// accurate one that MakePoint takes at the converged point. Otherwise Newton with a fresh
// Jacobian at every iteration (the nearby one, if given, serving the first).
Correction Engine::CorrectNewton(const VectorXd& guess, const VectorXd& a, double b,
                                 const double* pinned, const MatrixXd* nearby_jacobian) {
  // A chord iteration that shrinks the residual by less than this factor is slower than a
  // fresh Jacobian (2 (n + 1) residuals by central differences) would be.
  constexpr double kChordContraction = 0.25;
  // A chord iteration pays where a Jacobian costs 2 (n + 1) residuals, not where the problem
  // gives it for about the cost of one (the exact stride Jacobian, a curve's augmented system).
  const bool chord = nearby_jacobian != nullptr && differenced_jacobian_;
  Correction c;
  c.u = guess;
  MatrixXd jac, bordered(n_ + 1, n_ + 1);
  VectorXd rhs(n_ + 1), du(n_ + 1);
  Eigen::FullPivLU<MatrixXd> lu;
  bool factored = false;
  // The best iterate so far (the chord goes back to it when an iteration does not contract).
  VectorXd best_u, best_f;
  double best_residual = 0;
  bool jacobian_at_best = false;  // the factored Jacobian was taken at best_u
  const auto factor = [&](const MatrixXd& j) {
    bordered.topRows(n_) = j;
    bordered.row(n_) = a.transpose();
    lu.compute(bordered);
    factored = lu.isInvertible();
    return factored;
  };
  for (int it = 0;; ++it) {
    if (!EvalF(c.u, pinned, &c.f)) {
      c.why = "the residual cannot be evaluated at " + Where(c.u, pinned) +
              (it == 0 ? " (predicted point)" : " (Newton iterate " + std::to_string(it) + ")");
      return c;
    }
    c.residual = c.f.lpNorm<Eigen::Infinity>();
    c.iterations = it;
    if (c.residual <= o_.residual_tolerance) {
      c.ok = true;
      if (chord) Polish(a, b, pinned, &c);
      return c;
    }
    if (it == o_.max_corrector_iterations) {
      c.why = "no convergence in " + std::to_string(it) +
              " Newton iterations (max |F| = " + NumberForMessage(c.residual) +
              " > residual_tolerance " + NumberForMessage(o_.residual_tolerance) + ") at " +
              Where(c.u, pinned);
      return c;
    }
    bool fresh = !chord || !factored;
    if (chord && jacobian_at_best && !(c.residual < best_residual)) {
      // A step with a fresh Jacobian at the best iterate did not lower the residual: the
      // predicted point is outside Newton's basin (a shorter step is cheaper than iterating on).
      c.why = "Newton diverges (max |F| = " + NumberForMessage(c.residual) + " after " +
              NumberForMessage(best_residual) + ") at " + Where(c.u, pinned);
      return c;
    }
    if (chord && factored && !(c.residual <= kChordContraction * best_residual)) {
      // The chord does not contract: a fresh Jacobian at the best iterate.
      ++c.fresh_jacobians;
      if (best_residual < c.residual) {
        c.u = best_u;
        c.f = best_f;
        c.residual = best_residual;
      }
      fresh = true;
    }
    if (it == 0 || c.residual < best_residual) {
      best_u = c.u;
      best_f = c.f;
      best_residual = c.residual;
      jacobian_at_best = false;
    }
    if (fresh) {
      if (it == 0 && nearby_jacobian != nullptr) {
        jac = *nearby_jacobian;
      } else if (!EvalJ(c.u, pinned, c.f, &jac)) {
        c.why = "the Jacobian cannot be evaluated at " + Where(c.u, pinned);
        return c;
      } else {
        jacobian_at_best = c.residual <= best_residual;
      }
      if (!factor(jac)) {
        c.why = "singular bordered Jacobian at " + Where(c.u, pinned);
        return c;
      }
    }
    rhs.head(n_) = -c.f;
    rhs(n_) = b - a.dot(c.u);
    du = lu.solve(rhs);
    if (!du.allFinite()) {
      c.why = "non-finite Newton step at " + Where(c.u, pinned);
      return c;
    }
    ++c_->corrector_iterations;
    c.u += du;
    if (pinned != nullptr) c.u(n_) = w_ * *pinned;
    // A step at round-off level that leaves the residual above tolerance: the tolerance is
    // below the noise of F (e.g. the integrator's), so further iterations cannot help.
    if (du.lpNorm<Eigen::Infinity>() <= 1e-15 * (1 + c.u.lpNorm<Eigen::Infinity>()) && it > 0) {
      if (!EvalF(c.u, pinned, &c.f)) continue;
      c.residual = c.f.lpNorm<Eigen::Infinity>();
      c.iterations = it + 1;
      c.ok = c.residual <= o_.residual_tolerance;
      if (!c.ok) {
        c.why = "Newton stalls at max |F| = " + NumberForMessage(c.residual) +
                " above residual_tolerance " + NumberForMessage(o_.residual_tolerance) +
                " (tolerance below the noise of F?) at " + Where(c.u, pinned);
      }
      return c;
    }
  }
}

// The chord iteration stops just below the tolerance (it converges linearly): one Newton step
// with the accurate Jacobian at the converged point, which the point needs anyway, takes it as
// close to the branch as Newton's quadratic convergence would. The Jacobian is kept for
// MakePoint; it was taken at the iterate before that step (within the residual tolerance of the
// point, far inside the differences' own error). If the step does not lower the residual (F's
// noise), the point stays where it was, its Jacobian exactly its own.
void Engine::Polish(const VectorXd& a, double b, const double* pinned, Correction* c) {
  if (!EvalJ(c->u, pinned, c->f, &c->jacobian)) {
    c->jacobian.resize(0, 0);
    return;
  }
  MatrixXd bordered(n_ + 1, n_ + 1);
  bordered.topRows(n_) = c->jacobian;
  bordered.row(n_) = a.transpose();
  VectorXd rhs(n_ + 1);
  rhs.head(n_) = -c->f;
  rhs(n_) = b - a.dot(c->u);
  const Eigen::FullPivLU<MatrixXd> lu(bordered);
  if (!lu.isInvertible()) return;
  VectorXd u = c->u + lu.solve(rhs);
  if (pinned != nullptr) u(n_) = w_ * *pinned;
  VectorXd f;
  if (!u.allFinite() || !EvalF(u, pinned, &f)) return;
  const double residual = f.lpNorm<Eigen::Infinity>();
  if (!(residual < c->residual)) return;
  ++c_->corrector_iterations;
  c->u = u;
  c->f = f;
  c->residual = residual;
}

Correction Engine::CorrectCeres(const VectorXd& guess, const VectorXd& a, double b,
                                const double* pinned) {
  Correction c;
  c.u = guess;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem cp(po);
  BorderedCost cost(this, a, b, pinned);
  cp.AddResidualBlock(&cost, nullptr, c.u.data());
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o_.max_corrector_iterations;
  so.function_tolerance = 1e-20;
  so.gradient_tolerance = 1e-30;
  so.parameter_tolerance = 1e-16;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ToleranceCallback callback(o_.residual_tolerance);
  so.callbacks.push_back(&callback);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &cp, &summary);
  c.iterations = static_cast<int>(summary.iterations.size()) - 1;
  c_->corrector_iterations += std::max(0, c.iterations);
  if (pinned != nullptr) c.u(n_) = w_ * *pinned;
  if (!EvalF(c.u, pinned, &c.f)) {
    c.why = "the residual cannot be evaluated at " + Where(c.u, pinned) +
            " (Ceres: " + summary.message + ")";
    return c;
  }
  c.residual = c.f.lpNorm<Eigen::Infinity>();
  c.ok = c.residual <= o_.residual_tolerance;
  if (!c.ok) {
    c.why = "no convergence in " + std::to_string(c.iterations) +
            " Ceres iterations (max |F| = " + NumberForMessage(c.residual) + ", " +
            summary.message + ") at " + Where(c.u, pinned);
  }
  return c;
}

}  // namespace hybridgait::continuation_internal
