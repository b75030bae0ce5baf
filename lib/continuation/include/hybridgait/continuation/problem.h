// The abstract problem that pseudo-arclength continuation works on: solutions (x, lambda) of
// F(x, lambda) = 0 with x in R^n and F: R^(n+1) -> R^n, lambda being one named parameter.
//
// For a limit cycle F is the periodicity residual P(x; lambda) - x of a stride map P (see
// FixedPointProblem below and limit_cycle_problem.h); for tests it is any algebraic function.
//
// Contract for implementers:
// - Residual() may fail cleanly (a walker that falls, a state outside the domain): it returns
//   EvalStatus::kFailed and the continuation treats the point as "no solution here" (it shrinks the
//   step). It never throws for a numerical outcome.
// - Jacobian() is optional: return kNotProvided and the continuation takes finite differences.
// - Multipliers() is optional: the stability of a solution, as the multipliers of the map whose
//   fixed point the solution is (|mu| < 1 for all mu: stable). FixedPointProblem provides it.
// - Describe() gives what is written with every point: a named state and the problem's named
//   outputs (OutputNames(); for a limit cycle the model's stride outputs, for a generic problem
//   none).
// Methods are non-const because problems usually own simulators and counters; one problem object
// serves one continuation at a time (not thread-safe).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/declare_name_table.h"

namespace hybridgait {

enum class EvalStatus {
  kOk,           // evaluated
  kFailed,       // cannot be evaluated at this point (e.g. the walker fell); not an error
  kNotProvided,  // this problem does not implement the optional quantity
};
inline constexpr NamedValue<EvalStatus> kEvalStatusNames[] = {
    {EvalStatus::kOk, "ok"},
    {EvalStatus::kFailed, "failed"},
    {EvalStatus::kNotProvided, "not_provided"},
};
HYBRIDGAIT_NAME_TABLE(EvalStatus, kEvalStatuses, "evaluation status", kEvalStatusNames);

// What is recorded with every point of a branch besides (x, lambda).
struct PointData {
  // A named state (names from ContinuationProblem::StateNames()); for a limit cycle the full state
  // on the Poincare section, for a generic problem x itself.
  Eigen::VectorXd state;
  // The problem's outputs, one per ContinuationProblem::OutputNames() entry (for a limit cycle the
  // model's stride outputs: stride_time, step_length, speed, COT, ...); NaN where not defined.
  Eigen::VectorXd outputs;
};

class ContinuationProblem {
 public:
  virtual ~ContinuationProblem() = default;

  // n, the number of unknowns x (and of equations F).
  virtual int dimension() const = 0;
  // Names of x's entries (n of them), used in saved branches and messages. Default "x0", "x1", ...
  virtual std::vector<std::string> UnknownNames() const;
  // Name of lambda, e.g. "slope". Default "lambda".
  virtual std::string ParameterName() const { return "lambda"; }

  // F(x, lambda) into *residual (resized by the caller to n). kOk or kFailed.
  virtual EvalStatus Residual(const Eigen::VectorXd& x, double lambda, Eigen::VectorXd* residual) = 0;

  // Optional: [dF/dx, dF/dlambda], n x (n+1), into *jacobian (sized by the caller).
  virtual EvalStatus Jacobian(const Eigen::VectorXd& /*x*/, double /*lambda*/,
                              Eigen::MatrixXd* /*jacobian*/) {
    return EvalStatus::kNotProvided;
  }

  // Optional: the multipliers at a solution (x, lambda). `jacobian` is the n x (n+1) Jacobian of F
  // already computed there by the continuation (exact or finite differences), so a problem may
  // derive multipliers from it at no extra cost, or compute its own (e.g. exact Floquet multipliers).
  virtual EvalStatus Multipliers(const Eigen::VectorXd& /*x*/, double /*lambda*/,
                                 const Eigen::MatrixXd& /*jacobian*/,
                                 Eigen::VectorXcd* /*multipliers*/) {
    return EvalStatus::kNotProvided;
  }

  // Names of PointData::state. Default: UnknownNames().
  virtual std::vector<std::string> StateNames() const { return UnknownNames(); }
  // Names of PointData::outputs. Default: none.
  virtual std::vector<std::string> OutputNames() const { return {}; }
  // Fills *data at a solution. Default: state = x, outputs NaN.
  virtual EvalStatus Describe(const Eigen::VectorXd& x, double lambda, PointData* data);

  // The problem's own count of the work done so far (a limit-cycle problem counts the strides it
  // simulated), reported in ContinuationCounters::problem_work; -1 if the problem keeps none.
  virtual long WorkCount() const { return -1; }
};

// A fixed point x = P(x; lambda) of a map P: R^n -> R^n. F = P(x) - x, and the multipliers are the
// eigenvalues of dP/dx = dF/dx + I (Kuznetsov, "Elements of Applied Bifurcation Theory", ch. 4):
// the fixed point is stable if they all lie inside the unit circle.
class FixedPointProblem : public ContinuationProblem {
 public:
  // P(x; lambda) into *next (sized n by the caller). kOk or kFailed.
  virtual EvalStatus Map(const Eigen::VectorXd& x, double lambda, Eigen::VectorXd* next) = 0;

  EvalStatus Residual(const Eigen::VectorXd& x, double lambda, Eigen::VectorXd* residual) override;
  // Eigenvalues of the first n columns of `jacobian` plus the identity.
  EvalStatus Multipliers(const Eigen::VectorXd& x, double lambda, const Eigen::MatrixXd& jacobian,
                         Eigen::VectorXcd* multipliers) override;
};

// Multipliers of a map from the Jacobian [dF/dx, dF/dlambda] of F = P - x: eig(dF/dx + I), sorted
// by decreasing modulus.
Eigen::VectorXcd MapMultipliersFromResidualJacobian(const Eigen::MatrixXd& jacobian);

}  // namespace hybridgait
