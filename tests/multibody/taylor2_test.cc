// Taylor2 (the multibody layer's kinematics scalar) against an independent implementation of the
// same derivatives, Ceres's nested Jet Jet<Jet<double, 1>, N>, on expressions that use every
// supported operation; and with T = ceres::Jet (the flow map differentiated) against central
// differences of the double version.
#include "hybridgait/multibody/taylor2.h"

#include <cmath>
#include <random>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "hybridgait/multibody/mechanism.h"
#include "hybridgait/multibody/nested_jet.h"

namespace hybridgait::multibody {
namespace {

constexpr int kN = 3;

// An expression using + - * / among scalars and with doubles on both sides, unary minus,
// compound assignment, sin, cos, exp, sqrt, atan2 and SinCos (via DownAxes).
template <typename S>
S Expression(const S* q) {
  using std::atan2;
  using std::cos;
  using std::exp;
  using std::sin;
  using std::sqrt;
  S s, c;
  SinCos(q[0] + q[1], &s, &c);
  const Vec2<S> e = DownAxis(q[2]);
  S r = 2.0 * s * c - q[2] / 1.7 + 0.3 / (2.0 + cos(q[1]));
  r += sqrt(1.5 + q[0] * q[0]) * exp(0.2 * q[1]);
  r -= atan2(q[1] + 0.1, 1.2 - q[0]) * sin(q[2]);
  r *= 1.0 - 0.5 * e[1];
  r = -r + (e[0] * q[0] + e[1] * (2.0 - q[1])) + 1.0;
  r = r / 3.0;
  return r;
}

template <typename T>
using Nested = ceres::Jet<ceres::Jet<T, 1>, kN>;

TEST(Taylor2, MatchesNestedJetForEveryOperation) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    double q[kN], dq[kN];
    for (int k = 0; k < kN; ++k) {
      q[k] = u(rng);
      dq[k] = 2 * u(rng);
    }
    Taylor2<double, kN> qt[kN];
    Nested<double> qn[kN];
    for (int k = 0; k < kN; ++k) {
      qt[k] = Taylor2<double, kN>::Coordinate(q[k], dq[k], k);
      qn[k].a.a = q[k];
      qn[k].a.v[0] = dq[k];
      qn[k].v[k].a = 1.0;
    }
    const Taylor2<double, kN> t = Expression(qt);
    const Nested<double> n = Expression(qn);
    const double scale = 1 + std::fabs(n.a.a);
    EXPECT_NEAR(t.a, n.a.a, 1e-15 * scale);
    EXPECT_NEAR(t.d, n.a.v[0], 1e-14 * scale);
    double second = 0, first = 0;
    for (int k = 0; k < kN; ++k) {
      EXPECT_NEAR(t.g[k], n.v[k].a, 1e-14 * scale) << "gradient " << k;
      first += n.v[k].a * dq[k];
      second += n.v[k].v[0] * dq[k];  // dq^T H dq from the rows H dq
    }
    EXPECT_NEAR(t.d, first, 1e-13 * scale);
    EXPECT_NEAR(t.dd, second, 1e-13 * scale * (1 + std::fabs(second)));
    EXPECT_EQ(hybridgait::ScalarValue(t), t.a);
  }
}

TEST(Taylor2, SecondDerivativeAlongTheMotionMatchesFiniteDifferences) {
  // s(q + dq t): d = ds/dt and dd = d^2 s/dt^2 at t = 0, by central differences of the plain
  // double expression.
  const double q[kN] = {0.3, -0.4, 0.9}, dq[kN] = {0.7, 1.1, -0.6};
  Taylor2<double, kN> qt[kN];
  for (int k = 0; k < kN; ++k) qt[k] = Taylor2<double, kN>::Coordinate(q[k], dq[k], k);
  const Taylor2<double, kN> t = Expression(qt);
  auto at = [&](double tau) {
    double x[kN];
    for (int k = 0; k < kN; ++k) x[k] = q[k] + tau * dq[k];
    return Expression(x);
  };
  const double h = 1e-4;
  EXPECT_NEAR(t.a, at(0), 1e-15);
  EXPECT_NEAR(t.d, (at(h) - at(-h)) / (2 * h), 1e-7);
  EXPECT_NEAR(t.dd, (at(h) - 2 * at(0) + at(-h)) / (h * h), 1e-5);
}

TEST(Taylor2, OverJetsTheDerivativesOfEveryPartMatchFiniteDifferences) {
  // T = Jet<double, 2> seeded on (q0, dq1): every part of the Taylor2 result is differentiated
  // exactly, as when a flow map built with the layer is itself differentiated.
  using J = ceres::Jet<double, 2>;
  const double q[kN] = {0.2, 0.5, -0.3}, dq[kN] = {-0.4, 0.8, 1.3};
  auto evaluate = [&](double q0, double dq1) {
    Taylor2<double, kN> x[kN];
    for (int k = 0; k < kN; ++k) {
      x[k] = Taylor2<double, kN>::Coordinate(k == 0 ? q0 : q[k], k == 1 ? dq1 : dq[k], k);
    }
    return Expression(x);
  };
  Taylor2<J, kN> x[kN];
  for (int k = 0; k < kN; ++k) {
    J qk(q[k]), dqk(dq[k]);
    if (k == 0) qk = J(q[0], 0);
    if (k == 1) dqk = J(dq[1], 1);
    x[k] = Taylor2<J, kN>::Coordinate(qk, dqk, k);
  }
  const Taylor2<J, kN> t = Expression(x);
  const double h = 1e-6;
  const Taylor2<double, kN> p0 = evaluate(q[0] + h, dq[1]), m0 = evaluate(q[0] - h, dq[1]);
  const Taylor2<double, kN> p1 = evaluate(q[0], dq[1] + h), m1 = evaluate(q[0], dq[1] - h);
  const Taylor2<double, kN> c = evaluate(q[0], dq[1]);
  EXPECT_NEAR(t.a.a, c.a, 1e-15);
  EXPECT_NEAR(t.dd.a, c.dd, 1e-14);
  EXPECT_NEAR(t.a.v[0], (p0.a - m0.a) / (2 * h), 1e-8);
  EXPECT_NEAR(t.d.v[0], (p0.d - m0.d) / (2 * h), 1e-8);
  EXPECT_NEAR(t.dd.v[0], (p0.dd - m0.dd) / (2 * h), 1e-7);
  EXPECT_NEAR(t.d.v[1], (p1.d - m1.d) / (2 * h), 1e-8);
  EXPECT_NEAR(t.dd.v[1], (p1.dd - m1.dd) / (2 * h), 1e-7);
  for (int k = 0; k < kN; ++k) EXPECT_NEAR(t.g[k].v[0], (p0.g[k] - m0.g[k]) / (2 * h), 1e-8);
}

}  // namespace
}  // namespace hybridgait::multibody
