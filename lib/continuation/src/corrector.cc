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

// Corrects `guess` onto F(u) = 0, a . u = b. `first_jacobian`, if given, serves the first
// iteration (the Jacobian at the previous point: one Jacobian saved per step).
Correction Engine::Correct(const VectorXd& guess, const VectorXd& a, double b, const double* pinned,
                           const MatrixXd* first_jacobian) {
  return o_.corrector == CorrectorMethod::kCeres
             ? CorrectCeres(guess, a, b, pinned)
             : CorrectNewton(guess, a, b, pinned, first_jacobian);
}

Correction Engine::CorrectNewton(const VectorXd& guess, const VectorXd& a, double b,
                                 const double* pinned, const MatrixXd* first_jacobian) {
  Correction c;
  c.u = guess;
  MatrixXd jac, bordered(n_ + 1, n_ + 1);
  VectorXd rhs(n_ + 1), du(n_ + 1);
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
      return c;
    }
    if (it == o_.max_corrector_iterations) {
      c.why = "no convergence in " + std::to_string(it) +
              " Newton iterations (max |F| = " + NumberForMessage(c.residual) +
              " > residual_tolerance " + NumberForMessage(o_.residual_tolerance) + ") at " +
              Where(c.u, pinned);
      return c;
    }
    if (it == 0 && first_jacobian != nullptr) {
      jac = *first_jacobian;
    } else if (!EvalJ(c.u, pinned, c.f, &jac)) {
      c.why = "the Jacobian cannot be evaluated at " + Where(c.u, pinned);
      return c;
    }
    bordered.topRows(n_) = jac;
    bordered.row(n_) = a.transpose();
    rhs.head(n_) = -c.f;
    rhs(n_) = b - a.dot(c.u);
    Eigen::FullPivLU<MatrixXd> lu(bordered);
    if (!lu.isInvertible()) {
      c.why = "singular bordered Jacobian at " + Where(c.u, pinned);
      return c;
    }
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
