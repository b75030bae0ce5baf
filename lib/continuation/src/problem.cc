#include "hybridgait/continuation/problem.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

namespace hybridgait {

std::vector<std::string> ContinuationProblem::UnknownNames() const {
  std::vector<std::string> names;
  for (int i = 0; i < dimension(); ++i) names.push_back("x" + std::to_string(i));
  return names;
}

EvalStatus ContinuationProblem::Describe(const Eigen::VectorXd& x, double /*lambda*/,
                                         PointData* data) {
  data->state = x;
  data->outputs = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(OutputNames().size()),
                                            std::numeric_limits<double>::quiet_NaN());
  return EvalStatus::kOk;
}

EvalStatus FixedPointProblem::Residual(const Eigen::VectorXd& x, double lambda,
                                       Eigen::VectorXd* residual) {
  const EvalStatus s = Map(x, lambda, residual);
  if (s != EvalStatus::kOk) return s;
  *residual -= x;
  return EvalStatus::kOk;
}

EvalStatus FixedPointProblem::Multipliers(const Eigen::VectorXd& /*x*/, double /*lambda*/,
                                          const Eigen::MatrixXd& jacobian,
                                          Eigen::VectorXcd* multipliers) {
  *multipliers = MapMultipliersFromResidualJacobian(jacobian);
  return multipliers->allFinite() ? EvalStatus::kOk : EvalStatus::kFailed;
}

Eigen::VectorXcd MapMultipliersFromResidualJacobian(const Eigen::MatrixXd& jacobian) {
  const Eigen::Index n = jacobian.rows();
  Eigen::MatrixXd dp = jacobian.leftCols(n);
  dp.diagonal().array() += 1.0;
  Eigen::VectorXcd mu = Eigen::EigenSolver<Eigen::MatrixXd>(dp, /*computeEigenvectors=*/false)
                            .eigenvalues();
  // Decreasing modulus; ties (conjugate pairs) by decreasing imaginary part, so the order is
  // deterministic and a pair is written as (a + bi, a - bi).
  std::sort(mu.data(), mu.data() + mu.size(), [](const std::complex<double>& a,
                                                 const std::complex<double>& b) {
    if (std::abs(a) != std::abs(b)) return std::abs(a) > std::abs(b);
    return a.imag() > b.imag();
  });
  return mu;
}

}  // namespace hybridgait
