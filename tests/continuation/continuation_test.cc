// Continuation on algebraic problems with closed-form branches: folds, period doubling,
// Neimark-Sacker, landing on the target, step control, failure statuses, resume.
#include "hybridgait/continuation/continuation.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hybridgait/core/errors.h"
#include "test_problems.h"

namespace hybridgait {
namespace {

using ::testing::HasSubstr;
using testing::Bratu2Problem;
using testing::BratuProblem;
using testing::DelayedLogisticMap;
using testing::LineProblem;
using testing::LogisticMap;
using testing::NoSolutionProblem;
using testing::QuadraticProblem;

// Root of x - lambda exp(x) = 0 in [lo, hi] by bisection (independent of the code under test).
double BratuRoot(double lambda, double lo, double hi) {
  auto f = [lambda](double x) { return x - lambda * std::exp(x); };
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if ((f(lo) < 0) == (f(mid) < 0)) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

int CountType(const Branch& b, BifurcationType t) {
  int n = 0;
  for (const Bifurcation& bif : b.bifurcations) n += bif.type == t;
  return n;
}

ContinuationOptions BratuOptions() {
  ContinuationOptions o;
  o.target = 0.2;
  o.initial_direction = +1;  // up the lower branch, through the fold, back down the upper one
  o.initial_step = 0.05;
  o.max_step = 0.2;
  o.max_points = 200;
  return o;
}

void ExpectBratuBranch(const ContinuationResult& r) {
  ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
  const Branch& b = r.branch;
  ASSERT_GE(b.points.size(), 5u);
  // Every point lies on the closed-form branch lambda = x exp(-x).
  for (const BranchPoint& p : b.points) {
    EXPECT_NEAR(p.parameter, p.x(0) * std::exp(-p.x(0)), 1e-10);
    EXPECT_LE(p.residual_norm, r.options.residual_tolerance);
  }
  // The first point is the lower root at 0.3, the last the upper root at the target 0.2, exactly.
  EXPECT_EQ(b.points.front().parameter, 0.3);
  EXPECT_NEAR(b.points.front().x(0), BratuRoot(0.3, 0, 1), 1e-10);
  EXPECT_EQ(b.points.back().parameter, 0.2);
  EXPECT_NEAR(b.points.back().x(0), BratuRoot(0.2, 1, 10), 1e-10);
  // One fold, at x = 1, lambda = 1/e.
  ASSERT_EQ(b.bifurcations.size(), 1u);
  const Bifurcation& fold = b.bifurcations[0];
  EXPECT_EQ(fold.type, BifurcationType::kFold);
  EXPECT_TRUE(fold.located);
  // On the branch, lambda = (x - F) exp(-x): a residual within residual_tolerance moves lambda by
  // at most residual_tolerance / e; at the fold lambda is quadratic in the arclength error.
  EXPECT_NEAR(fold.parameter, std::exp(-1.0), r.options.residual_tolerance);
  EXPECT_NEAR(fold.x(0), 1.0, 1e-6);
  EXPECT_LE(fold.parameter_low, fold.parameter);
  EXPECT_GE(fold.parameter_high, fold.parameter);
  // The nearest point is on the right side of the fold and close in arclength.
  const BranchPoint& near = b.points[static_cast<size_t>(fold.index)];
  EXPECT_LT(std::abs(near.arclength - fold.arclength), r.options.max_step);
  // Lambda increases up to the fold and decreases after it.
  for (size_t k = 1; k < b.points.size(); ++k) {
    const bool before = b.points[k].arclength <= fold.arclength;
    if (before) {
      EXPECT_GT(b.points[k].parameter, b.points[k - 1].parameter);
    } else if (b.points[k - 1].arclength >= fold.arclength) {
      EXPECT_LT(b.points[k].parameter, b.points[k - 1].parameter);
    }
  }
}

TEST(Continuation, PassesTheBratuFoldWithFiniteDifferences) {
  BratuProblem problem;
  const ContinuationResult r = Continue(problem, Eigen::VectorXd::Constant(1, 0.5), 0.3,
                                        BratuOptions());
  ExpectBratuBranch(r);
  EXPECT_EQ(r.counters.problem_work, -1);
  EXPECT_GT(r.counters.residual_evaluations, r.counters.points);
}

TEST(Continuation, PassesTheBratuFoldWithAnExactJacobian) {
  BratuProblem problem(/*exact_jacobian=*/true);
  const ContinuationResult r = Continue(problem, Eigen::VectorXd::Constant(1, 0.5), 0.3,
                                        BratuOptions());
  ExpectBratuBranch(r);
}

TEST(Continuation, PassesTheBratuFoldWithTheCeresCorrector) {
  BratuProblem problem;
  ContinuationOptions o = BratuOptions();
  o.corrector = CorrectorMethod::kCeres;
  ExpectBratuBranch(Continue(problem, Eigen::VectorXd::Constant(1, 0.5), 0.3, o));
}

TEST(Continuation, ANaturalParameterSweepStopsAtTheFold) {
  // The reason for pseudo-arclength: with lambda fixed beyond 1/e there is no solution, so a sweep
  // in lambda cannot pass the fold, while the arclength branch above does.
  BratuProblem problem;
  ContinuationOptions o = BratuOptions();
  o.target = 0.4;  // beyond the fold value 1/e = 0.3679: never reached, the branch turns back
  o.max_points = 60;
  const ContinuationResult r = Continue(problem, Eigen::VectorXd::Constant(1, 0.5), 0.3, o);
  EXPECT_EQ(r.status, ContinuationStatus::kMaxPoints) << r.message;
  double lambda_max = 0;
  for (const BranchPoint& p : r.branch.points) lambda_max = std::max(lambda_max, p.parameter);
  EXPECT_LE(lambda_max, std::exp(-1.0) + 1e-14);
  EXPECT_EQ(CountType(r.branch, BifurcationType::kFold), 1);
}

TEST(Continuation, PassesAFoldIn2D) {
  Bratu2Problem problem;
  ContinuationOptions o = BratuOptions();
  const ContinuationResult r = Continue(problem, Eigen::Vector2d(0.5, 0.25), 0.3, o);
  ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
  ASSERT_EQ(r.branch.bifurcations.size(), 1u);
  EXPECT_NEAR(r.branch.bifurcations[0].parameter, std::exp(-1.0), 1e-12);
  const double x_end = BratuRoot(0.2, 1, 10);
  EXPECT_NEAR(r.branch.points.back().x(0), x_end, 1e-10);
  EXPECT_NEAR(r.branch.points.back().x(1), x_end * x_end, 1e-9);
}

TEST(Continuation, ChordCorrectorTakesAboutOneJacobianPerCorrectionWithNewtonsAccuracy) {
  // The corrector iterates with the previous point's Jacobian (central differences here) and
  // takes one fresh Jacobian per converged point: far fewer than Newton's one per iteration,
  // with every point on the branch x1 = lambda exp(x1), x2 = x1^2 to Newton's accuracy.
  Bratu2Problem problem;
  const ContinuationResult r = Continue(problem, Eigen::Vector2d(0.5, 0.25), 0.3, BratuOptions());
  ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
  const ContinuationCounters& c = r.counters;
  const long corrections = c.points + c.steps_rejected + c.location_corrections + 1;
  EXPECT_LE(c.jacobian_evaluations, corrections + corrections / 4)
      << c.points << " points, " << c.corrector_iterations << " iterations";
  EXPECT_GT(c.corrector_iterations, c.jacobian_evaluations);
  for (const BranchPoint& p : r.branch.points) {
    const double x1 = p.x(0);
    EXPECT_LE(std::abs(x1 - p.parameter * std::exp(x1)), 1e-13) << p.parameter;
    EXPECT_LE(std::abs(p.x(1) - x1 * x1), 1e-13) << p.parameter;
  }
}

TEST(Continuation, QuadraticFoldAtZero) {
  QuadraticProblem problem;
  ContinuationOptions o;
  o.target = -1.5;
  o.initial_direction = +1;  // up to the fold at 0, then down the x < 0 half to -1.5
  const ContinuationResult r = Continue(problem, Eigen::VectorXd::Constant(1, 1.1), -1, o);
  ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
  EXPECT_NEAR(r.branch.points.front().x(0), 1, 1e-12);
  EXPECT_NEAR(r.branch.points.back().x(0), -std::sqrt(1.5), 1e-12);
  EXPECT_EQ(r.branch.points.back().parameter, -1.5);
  ASSERT_EQ(r.branch.bifurcations.size(), 1u);
  EXPECT_EQ(r.branch.bifurcations[0].type, BifurcationType::kFold);
  EXPECT_NEAR(r.branch.bifurcations[0].parameter, 0, 1e-14);
  EXPECT_NEAR(r.branch.bifurcations[0].x(0), 0, 1e-7);
}

TEST(Continuation, LogisticMapPeriodDoublingAtThree) {
  LogisticMap problem;
  ContinuationOptions o;
  o.target = 3.5;
  o.initial_step = 0.05;
  const ContinuationResult r = Continue(problem, Eigen::VectorXd::Constant(1, 0.55), 2.5, o);
  ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
  for (const BranchPoint& p : r.branch.points) {
    EXPECT_NEAR(p.x(0), 1 - 1 / p.parameter, 1e-10);
    ASSERT_TRUE(p.has_multipliers);
    ASSERT_EQ(p.multipliers.size(), 1);
    EXPECT_NEAR(p.multipliers(0).real(), 2 - p.parameter, 1e-8);  // central differences
    EXPECT_EQ(p.stable, p.parameter < 3);
  }
  ASSERT_EQ(r.branch.bifurcations.size(), 1u);
  const Bifurcation& pd = r.branch.bifurcations[0];
  EXPECT_EQ(pd.type, BifurcationType::kPeriodDoubling);
  EXPECT_TRUE(pd.located);
  EXPECT_NEAR(pd.parameter, 3, 1e-8);
  EXPECT_NEAR(pd.multipliers(0).real(), -1, 1e-7);
  EXPECT_LT(pd.parameter_high - pd.parameter_low, 1e-8);
  // The nearest point is the one closest in parameter.
  const double near = r.branch.points[static_cast<size_t>(pd.index)].parameter;
  for (const BranchPoint& p : r.branch.points) {
    EXPECT_LE(std::abs(near - 3), std::abs(p.parameter - 3) + 1e-12);
  }
}

TEST(Continuation, DelayedLogisticMapNeimarkSackerAtTwo) {
  DelayedLogisticMap problem;
  ContinuationOptions o;
  o.target = 2.5;
  o.initial_step = 0.05;
  const double x0 = 1 - 1 / 1.5;
  const ContinuationResult r = Continue(problem, Eigen::Vector2d(x0 + 0.01, x0 - 0.01), 1.5, o);
  ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
  for (const BranchPoint& p : r.branch.points) {
    const double xs = 1 - 1 / p.parameter;
    EXPECT_NEAR(p.x(0), xs, 1e-10);
    EXPECT_NEAR(p.x(1), xs, 1e-10);
    ASSERT_EQ(p.multipliers.size(), 2);
    // Complex pair with |mu|^2 = r - 1, trace 1.
    EXPECT_NEAR(std::norm(p.multipliers(0)), p.parameter - 1, 1e-8);
    EXPECT_NEAR(p.multipliers(0).real(), 0.5, 1e-8);
    EXPECT_GT(p.multipliers(0).imag(), 0);
    EXPECT_NEAR(p.multipliers(1).imag(), -p.multipliers(0).imag(), 1e-12);
    EXPECT_EQ(p.stable, p.parameter < 2);
  }
  ASSERT_EQ(r.branch.bifurcations.size(), 1u) << ToString(r.branch.bifurcations[1].type);
  const Bifurcation& ns = r.branch.bifurcations[0];
  EXPECT_EQ(ns.type, BifurcationType::kNeimarkSacker);
  EXPECT_TRUE(ns.located);
  EXPECT_NEAR(ns.parameter, 2, 1e-8);
  EXPECT_NEAR(std::abs(ns.multipliers(0)), 1, 1e-7);
}

TEST(Continuation, LandsExactlyOnTheTargetFromBothSides) {
  for (double target : {0.737, -0.737}) {
    LineProblem problem;
    ContinuationOptions o;
    o.target = target;
    o.initial_step = 0.1;
    const ContinuationResult r = Continue(problem, Eigen::VectorXd::Constant(1, 0), 0, o);
    ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
    EXPECT_EQ(r.branch.points.back().parameter, target);
    EXPECT_NEAR(r.branch.points.back().x(0), target, 1e-14);
    EXPECT_THAT(r.message, HasSubstr("reached mu = "));
  }
}

TEST(Continuation, StepGrowsOnEasyCorrectionsUpToMaxStep) {
  LineProblem problem;
  ContinuationOptions o;
  o.target = 10;
  o.initial_step = 0.01;
  o.max_step = 0.5;
  o.step_growth = 2;
  const ContinuationResult r = Continue(problem, Eigen::VectorXd::Constant(1, 0), 0, o);
  ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
  const auto& pts = r.branch.points;
  EXPECT_DOUBLE_EQ(pts[1].step, 0.01);
  EXPECT_DOUBLE_EQ(pts[2].step, 0.02);
  EXPECT_DOUBLE_EQ(pts[pts.size() - 2].step, 0.5);
  EXPECT_EQ(r.counters.steps_rejected, 0);
  // The arclength on x = lambda is sqrt(2) |lambda|.
  EXPECT_NEAR(pts.back().arclength, 10 * std::sqrt(2.0), 1e-9);
}

TEST(Continuation, LostBranchWhenTheResidualFails) {
  LineProblem problem(/*fail_above=*/0.5);
  ContinuationOptions o;
  o.target = 1;
  o.min_step = 1e-4;
  const ContinuationResult r = Continue(problem, Eigen::VectorXd::Constant(1, 0), 0, o);
  EXPECT_EQ(r.status, ContinuationStatus::kLostBranch);
  EXPECT_THAT(r.message, HasSubstr("lost the branch"));
  EXPECT_THAT(r.message, HasSubstr("cannot be evaluated"));
  EXPECT_GT(r.counters.steps_rejected, 0);
  const double last = r.branch.points.back().parameter;
  EXPECT_LE(last, 0.5);
  // The step shrank to min_step before giving up: the last point is within it of the boundary.
  EXPECT_GT(last, 0.5 - 2e-4);
}

TEST(Continuation, MaxPoints) {
  LineProblem problem;
  ContinuationOptions o;
  o.target = 100;
  o.max_points = 5;
  const ContinuationResult r = Continue(problem, Eigen::VectorXd::Constant(1, 0), 0, o);
  EXPECT_EQ(r.status, ContinuationStatus::kMaxPoints);
  EXPECT_EQ(r.branch.points.size(), 5u);
  EXPECT_EQ(r.counters.points, 5);
  EXPECT_THAT(r.message, HasSubstr("max_points = 5"));
}

TEST(Continuation, NoStartPoint) {
  NoSolutionProblem problem;
  ContinuationOptions o;
  o.target = 1;
  const ContinuationResult r = Continue(problem, Eigen::VectorXd::Constant(1, 0.3), 0, o);
  EXPECT_EQ(r.status, ContinuationStatus::kNoStartPoint);
  EXPECT_THAT(r.message, HasSubstr("no solution at the start lambda = 0"));
  EXPECT_TRUE(r.branch.points.empty());
}

TEST(Continuation, CallbackStops) {
  LineProblem problem;
  ContinuationOptions o;
  o.target = 1;
  int calls = 0;
  const ContinuationResult r =
      Continue(problem, Eigen::VectorXd::Constant(1, 0), 0, o,
               [&calls](const Branch& b) { return ++calls < 3 && !b.points.empty(); });
  EXPECT_EQ(r.status, ContinuationStatus::kStopped);
  EXPECT_EQ(r.branch.points.size(), 3u);
}

TEST(Continuation, ResumeContinuesFromTheLastTwoPoints) {
  BratuProblem problem;
  ContinuationOptions o = BratuOptions();
  o.max_points = 4;  // stops below the fold
  const ContinuationResult first = Continue(problem, Eigen::VectorXd::Constant(1, 0.5), 0.3, o);
  ASSERT_EQ(first.status, ContinuationStatus::kMaxPoints);
  ASSERT_LT(first.branch.points.back().parameter, std::exp(-1.0));
  ASSERT_TRUE(first.branch.bifurcations.empty());
  o.max_points = 200;
  const ContinuationResult second = Resume(problem, first.branch, o);
  ExpectBratuBranch(second);
  for (size_t k = 0; k + 1 < first.branch.points.size(); ++k) {
    EXPECT_EQ(second.branch.points[k].parameter, first.branch.points[k].parameter);
  }
  // It went on upwards (the direction of the last secant), not back to the start.
  EXPECT_GT(second.branch.points[first.branch.points.size()].parameter,
            first.branch.points.back().parameter);
}

TEST(Continuation, ResumeRejectsMismatchedBranches) {
  BratuProblem problem;
  Branch b;
  b.parameter = "lambda";
  b.unknown_names = {"x0"};
  ContinuationOptions o;
  o.target = 1;
  EXPECT_THAT([&] { Resume(problem, b, o); },
              ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("at least two are needed")));
  b.points.resize(2);
  b.unknown_names = {"q"};
  EXPECT_THAT([&] { Resume(problem, b, o); },
              ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("unknowns (q) differ")));
}

TEST(ContinuationOptions, IsValidNamesTheOption) {
  ContinuationOptions o;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));  // no target
  EXPECT_THAT(why, HasSubstr("target"));
  o.target = 1;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.initial_step = 1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("initial_step = 1 is invalid; valid: in [min_step, max_step]"));
  o = ContinuationOptions{};
  o.target = 1;
  o.step_shrink = 1.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("step_shrink = 1.5"));
  o.step_shrink = 0.5;
  o.max_points = 1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("max_points = 1 is invalid: must be an integer from 2 to 1000000"));
}

TEST(Continuation, ContinueRejectsBadArguments) {
  BratuProblem problem;
  ContinuationOptions o;
  EXPECT_THAT([&] { Continue(problem, Eigen::VectorXd::Zero(1), 0.3, o); },
              ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("ContinuationOptions::target")));
  o.target = 0.3;
  EXPECT_THAT([&] { Continue(problem, Eigen::VectorXd::Zero(1), 0.3, o); },
              ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("equals the target")));
  o.target = 1;
  EXPECT_THAT([&] { Continue(problem, Eigen::VectorXd::Zero(2), 0.3, o); },
              ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("x0 has 2 entries")));
}

}  // namespace
}  // namespace hybridgait
