// Two-parameter curves of gait bifurcations (BifurcationCurveProblem, ContinueBifurcationCurve):
// every point of a period-doubling curve is a gait with a multiplier -1 (checked by central
// differences of the stride map, independently of the exact Jacobians the curve is built on), and
// the curve passes through the period doublings that one-parameter continuation finds at fixed
// values of the other parameter.
#include "hybridgait/continuation/bifurcation_curve.h"

#include <cmath>
#include <complex>
#include <memory>

#include <gtest/gtest.h>

#include "builtin_models.h"
#include "curve_case.h"
#include "hybridgait/continuation/limit_cycle_problem.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/cycles/floquet.h"
#include "hybridgait/modelfile/model_file.h"

namespace hybridgait {
namespace {

StrideMapOptions Tolerances() {
  StrideMapOptions o;
  o.simulator.rtol = 1e-10;
  o.simulator.atol = 1e-12;
  return o;
}

LimitCycleProblemOptions Exact(const char* parameter) {
  LimitCycleProblemOptions lo;
  lo.parameter = parameter;
  lo.stride_map = Tolerances();
  lo.jacobian = LimitCycleJacobian::kExact;
  return lo;
}

// The period doubling of the compass gait's branch in slope at hip mass `mh`, by one-parameter
// continuation only: the default gait continued in mh at the default slope, then in slope.
Bifurcation CompassPeriodDoublingInSlope(const HybridModel& m, double mh) {
  const Eigen::VectorXd p0 = m.DefaultParameters();
  const int imh = m.parameters().IndexOf("mh");
  const double slope0 = p0(m.parameters().IndexOf("slope"));
  ContinuationOptions o;
  o.residual_tolerance = 1e-9;
  o.max_points = 400;
  Eigen::VectorXd state = m.DefaultContinuousState();
  CycleOptions co;
  co.compute_floquet = false;
  if (mh != p0(imh)) {
    LimitCycleProblem in_mh(m, Exact("mh"), p0, state, m.DefaultDiscreteState());
    const CycleResult start = in_mh.FindCycle(state, p0(imh), co);
    EXPECT_TRUE(start.converged()) << start.message;
    o.target = mh;
    o.parameter_weight = 0.1;
    const ContinuationResult r = Continue(in_mh, in_mh.FreeCoordinates(start.state), p0(imh), o);
    EXPECT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
    state = r.branch.points.back().data.state;
  }
  Eigen::VectorXd p = p0;
  p(imh) = mh;
  LimitCycleProblem in_slope(m, Exact("slope"), p, state, m.DefaultDiscreteState());
  const CycleResult start = in_slope.FindCycle(state, slope0, co);
  EXPECT_TRUE(start.converged()) << start.message;
  o.target = 0.3;
  o.parameter_weight = 1;
  const ContinuationResult r =
      Continue(in_slope, in_slope.FreeCoordinates(start.state), slope0, o);
  for (const Bifurcation& b : r.branch.bifurcations) {
    if (b.type == BifurcationType::kPeriodDoubling && b.located) return b;
  }
  ADD_FAILURE() << "no period doubling in slope at mh = " << mh << ": " << r.message;
  return {};
}

// The multiplier of the gait at `state` nearest -1, by central differences.
std::complex<double> NearestMinusOne(const HybridModel& m, const Eigen::VectorXd& state,
                                     const Eigen::VectorXd& p) {
  FloquetOptions fo;
  fo.method = FloquetMethod::kFiniteDifference;
  StrideMap map(m, Tolerances());
  const FloquetResult f = ComputeFloquet(map, state, m.DefaultDiscreteState(), p, fo);
  EXPECT_TRUE(f.ok()) << f.message;
  std::complex<double> best(0, 0);
  for (const std::complex<double>& mu : f.NonTrivial()) {
    if (std::abs(mu + 1.0) < std::abs(best + 1.0)) best = mu;
  }
  return best;
}

TEST(BifurcationCurve, CompassGaitPeriodDoublingOverHipMassPassesThroughOneParameterDoublings) {
  const auto m = BuiltinModels().Create("compass_gait");
  const int imh = m->parameters().IndexOf("mh");
  const int islope = m->parameters().IndexOf("slope");
  const double mh0 = m->DefaultParameters()(imh);  // 10 kg, mh / m = 2
  const Bifurcation pd0 = CompassPeriodDoublingInSlope(*m, mh0);

  // Up to mh = 15 (mh / m = 3).
  CurveCase k(BifurcationType::kPeriodDoubling, "mh", "slope", 15, pd0.parameter, 1e-9, 0.2);
  k.curve.stride_map = Tolerances();
  k.continuation.parameter_weight = 0.1;
  const BifurcationCurveResult r = k.Continue(*m);
  ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
  ASSERT_GE(r.points.size(), 3u);
  // The curve starts at the one-parameter doubling and ends exactly on the target.
  EXPECT_NEAR(r.start.parameter, pd0.parameter, 1e-9);
  EXPECT_EQ(r.points.front().parameter, mh0);
  EXPECT_NEAR(r.points.front().second, pd0.parameter, 1e-8);
  EXPECT_EQ(r.points.back().parameter, 15);
  // Every point is a period doubling: a multiplier -1 by central differences.
  for (const BifurcationCurvePoint& pt : r.points) {
    Eigen::VectorXd p = m->DefaultParameters();
    p(imh) = pt.parameter;
    p(islope) = pt.second;
    const std::complex<double> mu = NearestMinusOne(*m, pt.state, p);
    EXPECT_NEAR(mu.real(), -1, 2e-6) << "mh " << pt.parameter << " slope " << pt.second;
    EXPECT_NEAR(mu.imag(), 0, 1e-9);
  }
  // At the end, the one-parameter continuation at mh = 15 finds its doubling where the curve is.
  const Bifurcation pd15 = CompassPeriodDoublingInSlope(*m, 15);
  EXPECT_NEAR(r.points.back().second, pd15.parameter, 1e-8);
  EXPECT_GT(std::abs(pd15.parameter - pd0.parameter), 1e-3);  // the doubling moved
}

TEST(BifurcationCurve, RejectsTheSameParameterTwiceAndAnEmptySecond) {
  const auto m = BuiltinModels().Create("compass_gait");
  BifurcationCurveOptions o;
  o.parameter = "mh";
  o.second = "mh";
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("name another"), std::string::npos) << why;
  o.second = "";
  EXPECT_FALSE(o.IsValid(&why));
  o.second = "slop";
  ContinuationOptions c;
  c.target = 12;
  EXPECT_THROW(ContinueBifurcationCurve(*m, o, m->DefaultParameters(), m->DefaultContinuousState(),
                                        m->DefaultDiscreteState(), c),
               UnknownName);
}

}  // namespace
}  // namespace hybridgait

namespace hybridgait {
namespace {

// The augmented system's Jacobian (exact stride Jacobians; directional differences for the test
// function's row) against central differences of its residual, at a point near the curve.
TEST(BifurcationCurve, JacobianAgreesWithCentralDifferencesOfTheResidual) {
  const auto m = BuiltinModels().Create("compass_gait");
  BifurcationCurveOptions o;
  o.type = BifurcationType::kPeriodDoubling;
  o.parameter = "mh";
  o.second = "slope";
  o.stride_map = Tolerances();
  const Bifurcation pd = CompassPeriodDoublingInSlope(*m, 10);
  BifurcationCurveProblem problem(*m, o, m->DefaultParameters(), m->DefaultContinuousState(),
                                  m->DefaultDiscreteState());
  Eigen::VectorXd u;
  std::string why;
  ASSERT_TRUE(problem.Start(pd.x, pd.parameter, 10, &u, &why)) << why;
  u(0) += 1e-3;  // off the curve, where every row matters
  const int d = problem.dimension();
  Eigen::MatrixXd J;
  ASSERT_EQ(problem.Jacobian(u, 10.0, &J), EvalStatus::kOk);
  ASSERT_EQ(J.rows(), d);
  ASSERT_EQ(J.cols(), d + 1);
  Eigen::MatrixXd fd(d, d + 1);
  for (int k = 0; k <= d; ++k) {
    const double h = 1e-5 * (k < d ? std::max(1.0, std::abs(u(k))) : 10.0);
    Eigen::VectorXd up = u, um = u, rp, rm;
    double lp = 10, lm = 10;
    if (k < d) {
      up(k) += h;
      um(k) -= h;
    } else {
      lp += h;
      lm -= h;
    }
    ASSERT_EQ(problem.Residual(up, lp, &rp), EvalStatus::kOk);
    ASSERT_EQ(problem.Residual(um, lm, &rm), EvalStatus::kOk);
    fd.col(k) = (rp - rm) / (2 * h);
  }
  for (int i = 0; i < d; ++i) {
    for (int k = 0; k <= d; ++k) {
      EXPECT_NEAR(J(i, k), fd(i, k), 1e-4 * std::max(1.0, std::abs(fd(i, k))))
          << "row " << i << " column " << k;
    }
  }
}

}  // namespace
}  // namespace hybridgait

namespace hybridgait {
namespace bifurcation_curve_test {

// The map x -> x + a + b x - x^3 of cusp_map.toml: its fold curve is (a, b) = (-2 x^3, 3 x^2),
// with the cusp at a = b = 0 (x = 0), where the fold's normal form -3 x (times the null vector's
// orientation) changes sign.

TEST(BifurcationCurve, CuspOfAFoldCurveIsLocatedOnTheCurveNotInterpolated) {
  const std::unique_ptr<HybridModel> m = modelfile::LoadModelFile(HYBRIDGAIT_CUSP_MAP);
  const BifurcationCurveResult r =
      CurveCase(BifurcationType::kFold, "a", "b", 0.25, 0.75, 1e-11, 0.1).Continue(*m);
  ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
  EXPECT_NEAR(r.start.parameter, 0.75, 1e-9);  // the fold of the branch in b at a = -1/4
  const int ix = m->continuous_states().IndexOf("x", "cusp_map");
  // Every point is on the closed-form fold curve.
  for (const BifurcationCurvePoint& p : r.points) {
    const double x = p.state(ix);
    EXPECT_NEAR(p.parameter, -2 * x * x * x, 1e-9) << "x " << x;
    EXPECT_NEAR(p.second, 3 * x * x, 1e-9) << "x " << x;
  }
  ASSERT_EQ(r.codim2.size(), 1u);
  const CodimTwoPoint& cusp = r.codim2[0];
  EXPECT_EQ(cusp.type, "cusp");
  ASSERT_TRUE(cusp.located) << cusp.message;
  EXPECT_NEAR(cusp.parameter, 0, 1e-8);
  EXPECT_NEAR(cusp.second, 0, 1e-8);
  ASSERT_EQ(cusp.state.size(), m->ny());
  EXPECT_NEAR(cusp.state(ix), 0, 1e-7);
  ASSERT_EQ(cusp.multipliers.size(), 1);
  EXPECT_NEAR(cusp.multipliers(0).real(), 1, 1e-9);
  // The interpolation between the two points around it misses: b is 3 x^2 on the curve, and its
  // linear interpolation in the normal form (linear in x) is 3 x_k |x_k+1| > 0.
  EXPECT_GT(cusp.interpolated_second, 1e-6);
  EXPECT_GT(cusp.iterations, 0);
}

}  // namespace bifurcation_curve_test
}  // namespace hybridgait
