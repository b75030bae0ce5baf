// Algebraic test problems with closed-form branches, folds and bifurcations.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "hybridgait/continuation/problem.h"

namespace hybridgait::testing {

// F(x, lambda) = x - lambda exp(x) (the Bratu-like scalar problem): the branch lambda = x exp(-x)
// has a fold at x = 1, lambda = 1/e.
class BratuProblem : public ContinuationProblem {
 public:
  explicit BratuProblem(bool exact_jacobian = false) : exact_(exact_jacobian) {}
  int dimension() const override { return 1; }
  EvalStatus Residual(const Eigen::VectorXd& x, double lambda, Eigen::VectorXd* r) override {
    (*r)(0) = x(0) - lambda * std::exp(x(0));
    return EvalStatus::kOk;
  }
  EvalStatus Jacobian(const Eigen::VectorXd& x, double lambda, Eigen::MatrixXd* j) override {
    if (!exact_) return EvalStatus::kNotProvided;
    (*j)(0, 0) = 1 - lambda * std::exp(x(0));
    (*j)(0, 1) = -std::exp(x(0));
    return EvalStatus::kOk;
  }

 private:
  bool exact_;
};

// F = (x1 - lambda exp(x1), x2 - x1^2): the Bratu fold in a 2-D problem.
class Bratu2Problem : public ContinuationProblem {
 public:
  int dimension() const override { return 2; }
  EvalStatus Residual(const Eigen::VectorXd& x, double lambda, Eigen::VectorXd* r) override {
    (*r)(0) = x(0) - lambda * std::exp(x(0));
    (*r)(1) = x(1) - x(0) * x(0);
    return EvalStatus::kOk;
  }
};

// F(x, lambda) = x^2 + lambda: fold at (0, 0).
class QuadraticProblem : public ContinuationProblem {
 public:
  int dimension() const override { return 1; }
  EvalStatus Residual(const Eigen::VectorXd& x, double lambda, Eigen::VectorXd* r) override {
    (*r)(0) = x(0) * x(0) + lambda;
    return EvalStatus::kOk;
  }
};

// F = x - lambda, failing (like a walker that falls) for lambda > fail_above.
class LineProblem : public ContinuationProblem {
 public:
  explicit LineProblem(double fail_above = INFINITY) : fail_above_(fail_above) {}
  int dimension() const override { return 1; }
  std::string ParameterName() const override { return "mu"; }
  EvalStatus Residual(const Eigen::VectorXd& x, double lambda, Eigen::VectorXd* r) override {
    if (lambda > fail_above_) return EvalStatus::kFailed;
    (*r)(0) = x(0) - lambda;
    return EvalStatus::kOk;
  }

 private:
  double fail_above_;
};

// The logistic map P(x) = r x (1 - x): fixed point x* = 1 - 1/r with multiplier 2 - r, which
// crosses -1 (period doubling) at r = 3 (Strogatz, "Nonlinear Dynamics and Chaos", 10.3).
class LogisticMap : public FixedPointProblem {
 public:
  int dimension() const override { return 1; }
  std::string ParameterName() const override { return "r"; }
  std::vector<std::string> UnknownNames() const override { return {"x"}; }
  EvalStatus Map(const Eigen::VectorXd& x, double r, Eigen::VectorXd* next) override {
    (*next)(0) = r * x(0) * (1 - x(0));
    return EvalStatus::kOk;
  }
};

// The logistic map with two named outputs at every point: "speed" = r x (a key the branch JSON
// also writes on its own) and "slope" = r (1 - 2 x), the map's derivative (equal to the
// multiplier 2 - r on the branch).
class LogisticMapWithOutputs : public LogisticMap {
 public:
  std::vector<std::string> OutputNames() const override { return {"speed", "slope"}; }
  EvalStatus Describe(const Eigen::VectorXd& x, double r, PointData* data) override {
    data->state = x;
    data->outputs.resize(2);
    data->outputs << r * x(0), r * (1 - 2 * x(0));
    return EvalStatus::kOk;
  }
};

// The delayed logistic map (x, y) -> (r x (1 - y), x) (Kuznetsov, Elements of Applied Bifurcation
// Theory, example 4.3 / ch. 4.7): fixed point x = y = 1 - 1/r; the Jacobian there has
// trace 1 and determinant r - 1, so the multipliers are complex for r > 5/4 with |mu|^2 = r - 1,
// crossing the unit circle (Neimark-Sacker) at r = 2.
class DelayedLogisticMap : public FixedPointProblem {
 public:
  int dimension() const override { return 2; }
  std::string ParameterName() const override { return "r"; }
  std::vector<std::string> UnknownNames() const override { return {"x", "y"}; }
  EvalStatus Map(const Eigen::VectorXd& x, double r, Eigen::VectorXd* next) override {
    (*next)(0) = r * x(0) * (1 - x(1));
    (*next)(1) = x(0);
    return EvalStatus::kOk;
  }
};

// No real solution: F = x^2 + 1.
class NoSolutionProblem : public ContinuationProblem {
 public:
  int dimension() const override { return 1; }
  EvalStatus Residual(const Eigen::VectorXd& x, double /*lambda*/, Eigen::VectorXd* r) override {
    (*r)(0) = x(0) * x(0) + 1;
    return EvalStatus::kOk;
  }
};

}  // namespace hybridgait::testing
