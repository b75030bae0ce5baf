// The continuation's exact corrector with Dormand-Prince: the residual and Jacobian of a point
// from one integration of the stride with its sensitivities (StrideJacobian::ApplyAndCompute),
// against the two-pass CVODES path.
#include <algorithm>

#include <gtest/gtest.h>

#include "builtin_models.h"
#include "hybridgait/continuation/limit_cycle_problem.h"

namespace hybridgait {
namespace {

double MaxDiff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

// The continuation's exact corrector: residual and Jacobian at a point from one integration, the
// Jacobian that of the two-pass CVODES path to the tolerances.
TEST(OnePassContinuation, ResidualAndJacobianOfAPointIntegrateItOnce) {
  const auto model = BuiltinModels().Create("simplest_walker");
  LimitCycleProblemOptions o;
  o.parameter = "slope";
  o.jacobian = LimitCycleJacobian::kExact;
  LimitCycleProblemOptions cvode = o;
  o.stride_map.simulator.method = IntegratorMethod::kDopri5;
  LimitCycleProblem one(*model, o), two(*model, cvode);
  Eigen::VectorXd guess = model->DefaultContinuousState();
  guess[0] = 0.2;
  guess[1] = -0.2;
  const CycleResult c = one.FindCycle(guess, one.BaseParameterValue());
  ASSERT_TRUE(c.converged()) << c.message;
  const Eigen::VectorXd x = one.FreeCoordinates(c.state);
  const double lambda = one.BaseParameterValue();
  Eigen::VectorXd r1, r2;
  Eigen::MatrixXd j1, j2;
  ASSERT_EQ(one.Residual(x, lambda, &r1), EvalStatus::kOk);
  EXPECT_EQ(one.WorkCount(), 1);
  ASSERT_EQ(one.Jacobian(x, lambda, &j1), EvalStatus::kOk);
  EXPECT_EQ(one.WorkCount(), 1);  // the residual's integration gave the Jacobian
  PointData data;
  ASSERT_EQ(one.Describe(x, lambda, &data), EvalStatus::kOk);
  EXPECT_EQ(one.WorkCount(), 1);
  // Another point: integrated (once) for its Jacobian.
  Eigen::VectorXd x2 = x;
  x2[0] += 1e-4;
  ASSERT_EQ(one.Jacobian(x2, lambda, &j2), EvalStatus::kOk);
  EXPECT_EQ(one.WorkCount(), 2);
  // The corrector's first residual after a Jacobian (a predicted point, which reuses the last
  // point's Jacobian, or the converging iterate) is plain; the next one, an iterate whose Jacobian
  // follows, is one-pass and gives it.
  EXPECT_EQ(one.stride_map().strides_simulated(), 0);
  Eigen::VectorXd x3 = x;
  x3[0] -= 1e-4;
  ASSERT_EQ(one.Residual(x3, lambda, &r2), EvalStatus::kOk);
  EXPECT_EQ(one.stride_map().strides_simulated(), 1);
  EXPECT_EQ(one.WorkCount(), 3);
  ASSERT_EQ(one.Residual(x, lambda, &r2), EvalStatus::kOk);
  EXPECT_EQ(one.WorkCount(), 4);
  ASSERT_EQ(one.Jacobian(x, lambda, &j2), EvalStatus::kOk);
  EXPECT_EQ(one.WorkCount(), 4);
  EXPECT_EQ(one.stride_map().strides_simulated(), 1);
  EXPECT_EQ(j2, j1);  // the same integration as the first time, bit for bit
  EXPECT_LT(MaxDiff(r2, r1), 1e-15);
  ASSERT_EQ(two.Residual(x, lambda, &r2), EvalStatus::kOk);
  ASSERT_EQ(two.Jacobian(x, lambda, &j2), EvalStatus::kOk);
  EXPECT_LT(MaxDiff(r1, r2), 1e-8);
  EXPECT_LT(MaxDiff(j1, j2), 1e-6 * std::max(1.0, j2.cwiseAbs().maxCoeff()));
}

}  // namespace
}  // namespace hybridgait
