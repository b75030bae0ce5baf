// MinimizeBoxBfgs (hybridgait/optimize/box_bfgs.h) against known minima: Rosenbrock's valley
// (minimum (1, 1)), a quadratic whose minimum lies outside the box (the solution is its
// projection onto the bounds, exact for a diagonal Hessian), and a quadratic defined only on one
// side of an edge that the first step crosses: the step is halved, the points without a value
// are never taken for the minimum, and the minimum is still found.
#include "hybridgait/optimize/box_bfgs.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hybridgait {
namespace box_bfgs_test {

using Vec = Eigen::VectorXd;

// f = sum_i w_i (x_i - c_i)^2 with w = 1, 4, 9, 16.
struct Quadratic {
  Quadratic() : c(4), w(4) {
    c << 0.3, 0.7, 1.4, -0.2;
    w << 1, 4, 9, 16;
  }
  Vec c, w;
  double operator()(const Vec& x) const { return w.dot((x - c).cwiseAbs2()); }
  Vec Gradient(const Vec& x) const { return 2 * w.cwiseProduct(x - c); }
};

TEST(BoxBfgs, FindsRosenbrocksMinimum) {
  auto f = [](const Vec& x) {
    return 100 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1 - x[0], 2);
  };
  const BoxValue value = [&](const Vec& x, double* v) {
    *v = f(x);
    return true;
  };
  const BoxGradient gradient = [](const Vec& x, Vec* g) {
    *g = Vec(2);
    (*g)[0] = -400 * x[0] * (x[1] - x[0] * x[0]) - 2 * (1 - x[0]);
    (*g)[1] = 200 * (x[1] - x[0] * x[0]);
    return true;
  };
  BoxBfgsOptions o;
  o.max_evaluations = 400;
  o.ftol_rel = 0;
  o.initial_radius = 0.5;
  o.max_radius = 2;
  const BoxBfgsResult r = MinimizeBoxBfgs(value, gradient, Vec::Constant(2, -1.2).eval(),
                                          Vec::Constant(2, -2), Vec::Constant(2, 2), o);
  EXPECT_NE(r.stop, BoxBfgsStop::kMaxEvaluations);
  EXPECT_NEAR(r.x[0], 1, 1e-6);
  EXPECT_NEAR(r.x[1], 1, 1e-6);
  EXPECT_LT(r.f, 1e-12);
  EXPECT_EQ(r.failed, 0);
  EXPECT_LT(r.evaluations, 200);
}

// The box [0, 1]^4 cuts the quadratic's minimum c to (0.3, 0.7, 1, 0).
Vec Projected() {
  Vec x(4);
  x << 0.3, 0.7, 1, 0;
  return x;
}

TEST(BoxBfgs, StopsOnTheBoundsWhereTheGradientPushesOut) {
  const Quadratic q;
  const Vec projected = Projected();
  const BoxValue value = [&](const Vec& x, double* v) {
    *v = q(x);
    return true;
  };
  const BoxGradient gradient = [&](const Vec& x, Vec* g) {
    *g = q.Gradient(x);
    return true;
  };
  BoxBfgsOptions o;
  o.ftol_rel = 0;
  const BoxBfgsResult r =
      MinimizeBoxBfgs(value, gradient, Vec::Constant(4, 0.5), Vec::Zero(4), Vec::Ones(4), o);
  EXPECT_NE(r.stop, BoxBfgsStop::kMaxEvaluations);
  EXPECT_LT((r.x - projected).lpNorm<Eigen::Infinity>(), 1e-7);
  EXPECT_NEAR(r.f, q(projected), 1e-12);
}

// (x0 - 0.8)^2 + (x1 - 0.8)^2 defined only where x0 + x1 <= 1.7, from (0, 0) with a first step
// of length 1: it lands on (1, 1), beyond that edge, so it must be halved; the minimum (0.8, 0.8)
// lies inside, 0.07 from the edge.
TEST(BoxBfgs, HalvesStepsWithoutAValueAndStillReachesTheMinimum) {
  int outside = 0;
  Vec last;
  const BoxValue value = [&](const Vec& x, double* v) {
    last = x;
    if (x[0] + x[1] > 1.7) {
      ++outside;
      return false;
    }
    *v = std::pow(x[0] - 0.8, 2) + std::pow(x[1] - 0.8, 2);
    return true;
  };
  const BoxGradient gradient = [&](const Vec& x, Vec* g) {
    EXPECT_EQ(x, last);  // at the point just valued
    *g = 2 * (x.array() - 0.8).matrix();
    return true;
  };
  BoxBfgsOptions o;
  o.ftol_rel = 0;
  o.initial_radius = 1;
  o.max_radius = 1;
  const BoxBfgsResult r = MinimizeBoxBfgs(value, gradient, Vec::Zero(2), Vec::Zero(2),
                                          Vec::Ones(2), o);
  EXPECT_GT(outside, 0);  // the edge was met
  EXPECT_EQ(r.failed, outside);
  EXPECT_NE(r.stop, BoxBfgsStop::kMaxEvaluations);
  EXPECT_NEAR(r.x[0], 0.8, 1e-7);
  EXPECT_NEAR(r.x[1], 0.8, 1e-7);
  EXPECT_LT(r.evaluations, 30);
}

TEST(BoxBfgs, NoValueAtTheStartIsReported) {
  const BoxValue value = [](const Vec&, double*) { return false; };
  const BoxGradient gradient = [](const Vec&, Vec*) { return true; };
  const BoxBfgsResult r = MinimizeBoxBfgs(value, gradient, Vec::Zero(2), Vec::Constant(2, -1),
                                          Vec::Ones(2), BoxBfgsOptions{});
  EXPECT_EQ(r.stop, BoxBfgsStop::kNoStartValue);
  EXPECT_EQ(r.evaluations, 1);
  EXPECT_EQ(r.failed, 1);
}

}  // namespace box_bfgs_test
}  // namespace hybridgait
