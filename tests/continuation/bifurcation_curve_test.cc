// Two-parameter curves of gait bifurcations (BifurcationCurveProblem, ContinueBifurcationCurve):
// every point of a period-doubling curve is a gait with a multiplier -1 (checked by central
// differences of the stride map, independently of the exact Jacobians the curve is built on), and
// the curve passes through the period doublings that one-parameter continuation finds at fixed
// values of the other parameter.
#include "hybridgait/continuation/bifurcation_curve.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include <Eigen/Dense>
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

// The curve of `type` of a model file's map in (p1, p2) = (b, a) from b's default to `b_end`,
// started at the bifurcation of the branch in a nearest `a_near`.
BifurcationCurveResult MapCurve(const HybridModel& m, BifurcationType type, double b_end,
                                double a_near) {
  BifurcationCurveOptions o;
  o.type = type;
  o.parameter = "b";
  o.second = "a";
  ContinuationOptions c;
  c.target = b_end;
  c.residual_tolerance = 1e-11;
  c.max_step = 0.1;
  BifurcationCurveSearch search;
  search.near = a_near;
  return ContinueBifurcationCurve(m, o, m.DefaultParameters(), m.DefaultContinuousState(),
                                  m.DefaultDiscreteState(), c, search);
}

// The types of the codimension-two points of a curve, for failure messages.
std::string Types(const BifurcationCurveResult& r) {
  std::string out;
  for (const CodimTwoPoint& c : r.codim2) out += c.type + " at " + std::to_string(c.parameter) + "; ";
  return out;
}

// Both multipliers of a two-state map's point, sorted by real part.
std::pair<double, double> RealMultipliers(const Eigen::VectorXcd& mu) {
  EXPECT_EQ(mu.size(), 2);
  if (mu.size() != 2) return {std::numeric_limits<double>::quiet_NaN(), 0.0};
  EXPECT_NEAR(mu(0).imag(), 0, 1e-6);
  EXPECT_NEAR(mu(1).imag(), 0, 1e-6);
  return std::minmax(mu(0).real(), mu(1).real());
}

// The single codimension-two point of a two-state map's curve r: of `type`, located at
// p1 = b, p2 = a with the states x, y, each to 1e-8; nullptr (with the failures) otherwise.
const CodimTwoPoint* OneLocatedAt(const HybridModel& m, const BifurcationCurveResult& r,
                                  const std::string& type, double b, double a, double x,
                                  double y) {
  const int ix = m.continuous_states().IndexOf("x", m.name());
  const int iy = m.continuous_states().IndexOf("y", m.name());
  if (r.codim2.size() != 1) {
    ADD_FAILURE() << "codimension-two points: " << Types(r);
    return nullptr;
  }
  const CodimTwoPoint& c = r.codim2[0];
  EXPECT_EQ(c.type, type);
  if (!c.located || c.state.size() != m.ny()) {
    ADD_FAILURE() << c.type << " not located: " << c.message;
    return nullptr;
  }
  EXPECT_NEAR(c.parameter, b, 1e-8);
  EXPECT_NEAR(c.second, a, 1e-8);
  EXPECT_NEAR(c.state(ix), x, 1e-8);
  EXPECT_NEAR(c.state(iy), y, 1e-8);
  return &c;
}

// fold_flip_map.toml: x -> x + a + b x - x^2, y -> (x - 3/2) y + x. Its fold curve is
// a = -b^2 / 4 with x = b / 2, y = b / (5 - b) (x's multiplier 1 + b - 2 x = 1), along which y's
// multiplier x - 3/2 = b / 2 - 3/2 passes -1 at b = 1: the fold-flip (a, b) = (-1/4, 1),
// (x, y) = (1/2, 1/4), multipliers 1 and -1. No other codimension-two point on b in [1/2, 3/2]:
// the fold's normal form is nowhere zero and y's multiplier stays in [-5/4, -3/4].
TEST(BifurcationCurve, FoldFlipOfAFoldCurveIsLocatedAtItsClosedForm) {
  const std::unique_ptr<HybridModel> m = modelfile::LoadModelFile(HYBRIDGAIT_FOLD_FLIP_MAP);
  const BifurcationCurveResult r = MapCurve(*m, BifurcationType::kFold, 1.5, -0.0625);
  ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
  EXPECT_NEAR(r.start.parameter, -0.0625, 1e-9);  // the fold of the branch in a at b = 1/2
  const int ix = m->continuous_states().IndexOf("x", "fold_flip_map");
  const int iy = m->continuous_states().IndexOf("y", "fold_flip_map");
  ASSERT_GE(r.points.size(), 3u);
  for (const BifurcationCurvePoint& p : r.points) {
    const double b = p.parameter;
    EXPECT_NEAR(p.second, -b * b / 4, 1e-9) << "b " << b;
    EXPECT_NEAR(p.state(ix), b / 2, 1e-9) << "b " << b;
    EXPECT_NEAR(p.state(iy), b / (5 - b), 1e-9) << "b " << b;
  }
  EXPECT_EQ(r.points.back().parameter, 1.5);
  const CodimTwoPoint* ff = OneLocatedAt(*m, r, "fold_flip", 1, -0.25, 0.5, 0.25);
  ASSERT_NE(ff, nullptr);
  const auto [mu_minus, mu_plus] = RealMultipliers(ff->multipliers);
  EXPECT_NEAR(mu_minus, -1, 1e-8);
  EXPECT_NEAR(mu_plus, 1, 1e-8);
}

// resonance_1_2_map.toml, the Henon map x -> 1 - a x^2 + y, y -> b x: its period-doubling curve
// is a = 3 (1 - b)^2 / 4 with x = 2 / (3 (1 - b)), y = b x (a multiplier -1 where
// 1 - 2 a x - b = 0; the other is det / -1 = b), so both multipliers are -1 at b = -1: the 1:2
// resonance (a, b) = (3, -1), (x, y) = (1/3, -1/3), with the Jordan block [[-2, 1], [-1, 0]].
// There the flip's adjoint and direct null vectors are orthogonal: its normal-form coefficient
// changes sign through infinity (about +21 at b = -0.9, -24 at b = -1.1), which is no
// generalized flip, while the coefficient times p . q of the unit null vectors (the test
// function) keeps its sign, 0.96 to 1.125 in modulus on b in [-1.5, -0.5]. In closed form, with
// M = A + I = [[1 - 2 a x, 1], [b, 1]]: q ~ (1, -(1 - 2 a x)), p ~ (b, -(1 - 2 a x)) (unit), the
// map quadratic (C = 0, B(u, v) = (-2 a u_x v_x, 0)), so the test is <p, B(q, (I - A)^-1
// B(q, q))> / 2 and the coefficient that over p . q.
TEST(BifurcationCurve, Resonance12OfAPeriodDoublingCurveIsLocatedAtItsClosedForm) {
  const std::unique_ptr<HybridModel> m = modelfile::LoadModelFile(HYBRIDGAIT_RESONANCE_1_2_MAP);
  const BifurcationCurveResult r = MapCurve(*m, BifurcationType::kPeriodDoubling, -1.5, 1.6875);
  ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
  EXPECT_NEAR(r.start.parameter, 1.6875, 1e-9);  // the doubling of the branch in a at b = -1/2
  const int ix = m->continuous_states().IndexOf("x", "resonance_1_2_map");
  const int iy = m->continuous_states().IndexOf("y", "resonance_1_2_map");
  ASSERT_GE(r.points.size(), 3u);
  bool positive = false, negative = false;
  const double test_sign = r.points.front().normal_form_test > 0 ? 1 : -1;
  for (const BifurcationCurvePoint& p : r.points) {
    const double b = p.parameter;
    EXPECT_NEAR(p.second, 0.75 * (1 - b) * (1 - b), 1e-9) << "b " << b;
    EXPECT_NEAR(p.state(ix), 2 / (3 * (1 - b)), 1e-9) << "b " << b;
    EXPECT_NEAR(p.state(iy), 2 * b / (3 * (1 - b)), 1e-9) << "b " << b;
    const double a = p.second, x = p.state(ix), m00 = 1 - 2 * a * x;
    Eigen::Vector2d q(1, -m00), w(b, -m00);
    q.normalize();
    w.normalize();
    Eigen::Matrix2d A;
    A << -2 * a * x, 1, b, 0;
    const auto B = [a](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
      return Eigen::Vector2d(-2 * a * u(0) * v(0), 0);
    };
    const Eigen::Vector2d rq = (Eigen::Matrix2d::Identity() - A).inverse() * B(q, q);
    const double test = w.dot(B(q, rq)) / 2;  // odd in q and in p: compared in modulus
    EXPECT_NEAR(test_sign * p.normal_form_test, std::abs(test), 1e-6) << "b " << b;
    const double c = test / w.dot(q);  // even in both
    EXPECT_NEAR(p.normal_form, c, 1e-6 * std::max(1.0, std::abs(c))) << "b " << b;
    (p.normal_form > 0 ? positive : negative) = true;
  }
  EXPECT_TRUE(positive && negative);  // the coefficient itself passes through infinity
  EXPECT_EQ(r.points.back().parameter, -1.5);
  const CodimTwoPoint* r2 = OneLocatedAt(*m, r, "resonance_1_2", -1, 3, 1.0 / 3, -1.0 / 3);
  ASSERT_NE(r2, nullptr);
  // A double multiplier of a Jordan block: each computed one is off by the square root of the
  // Jacobian's error (that of the sensitivities' integration, about 1e-11: 3e-6 here); their sum
  // and product (trace -2 a x and determinant -b) are not.
  const auto [mu1, mu2] = RealMultipliers(r2->multipliers);
  EXPECT_NEAR(mu1, -1, 1e-5);
  EXPECT_NEAR(mu2, -1, 1e-5);
  EXPECT_NEAR(mu1 + mu2, -2, 1e-8);
  EXPECT_NEAR(mu1 * mu2, 1, 1e-8);
}

// resonance_1_1_map.toml: x -> x + y, y -> y + a - b x + x^2 + (b - 1) y. Its fold curve is
// a = b^2 / 4 with x = b / 2, y = 0 (det(A - I) = b - 2 x), along which the other multiplier is
// b: both are 1 at b = 1, the 1:1 resonance (a, b) = (1/4, 1), (x, y) = (1/2, 0), with
// A - I = [[0, 1], [0, 0]] a Jordan block. With q = (1, 0) and p = (1 - b, 1) / |.| the unit
// null vectors, the fold's coefficient p . B(q, q) / 2 / (p . q) = 1 / (1 - b) passes through
// infinity there, which is no cusp; times p . q (the test) it is 1 / sqrt(1 + (1 - b)^2).
TEST(BifurcationCurve, Resonance11OfAFoldCurveIsLocatedAtItsClosedForm) {
  const std::unique_ptr<HybridModel> m = modelfile::LoadModelFile(HYBRIDGAIT_RESONANCE_1_1_MAP);
  const BifurcationCurveResult r = MapCurve(*m, BifurcationType::kFold, 1.5, 0.0625);
  ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
  EXPECT_NEAR(r.start.parameter, 0.0625, 1e-9);  // the fold of the branch in a at b = 1/2
  const int ix = m->continuous_states().IndexOf("x", "resonance_1_1_map");
  const int iy = m->continuous_states().IndexOf("y", "resonance_1_1_map");
  ASSERT_GE(r.points.size(), 3u);
  const double test_sign = r.points.front().normal_form_test > 0 ? 1 : -1;
  for (const BifurcationCurvePoint& p : r.points) {
    const double b = p.parameter;
    EXPECT_NEAR(p.second, b * b / 4, 1e-9) << "b " << b;
    EXPECT_NEAR(p.state(ix), b / 2, 1e-9) << "b " << b;
    EXPECT_NEAR(p.state(iy), 0, 1e-9) << "b " << b;
    EXPECT_NEAR(test_sign * p.normal_form_test, 1 / std::hypot(1.0, 1 - b), 1e-6) << "b " << b;
  }
  const CodimTwoPoint* r1 = OneLocatedAt(*m, r, "resonance_1_1", 1, 0.25, 0.5, 0);
  ASSERT_NE(r1, nullptr);
  // As at the 1:2 resonance: each of the double multipliers to the square root of the
  // Jacobian's error, their sum and product (trace 1 + b, determinant b) closely.
  const auto [mu1, mu2] = RealMultipliers(r1->multipliers);
  EXPECT_NEAR(mu1, 1, 1e-5);
  EXPECT_NEAR(mu2, 1, 1e-5);
  EXPECT_NEAR(mu1 + mu2, 2, 1e-8);
  EXPECT_NEAR(mu1 * mu2, 1, 1e-8);
}

}  // namespace bifurcation_curve_test
}  // namespace hybridgait
