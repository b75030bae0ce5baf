// Continuation of gaits of the built-in walkers across slope, against closed forms (rimless wheel)
// and published results (Garcia et al. 1998 for the simplest walker).
#include "hybridgait/continuation/limit_cycle_problem.h"

#include <cmath>
#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "builtin_models.h"
#include "hybridgait/continuation/continuation.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/cycles/floquet.h"

namespace hybridgait {
namespace {

// The output `name` of a branch point (NaN if the branch has none of that name).
double Out(const Branch& b, const PointData& d, const std::string& name) {
  const int i = b.OutputIndex(name);
  return i >= 0 && i < d.outputs.size() ? d.outputs(i) : std::nan("");
}

using ::testing::HasSubstr;

// Rimless wheel (Coleman 1998 via Tedrake, Underactuated Robotics): the rolling fixed point just
// after touchdown and its multiplier, written out here independently of the model code.
double RimlessOmega(double slope, double alpha, double g, double l) {
  return std::cos(2 * alpha) / std::sin(2 * alpha) *
         std::sqrt(4 * (g / l) * std::sin(alpha) * std::sin(slope));
}

// Integrator tolerances of the walker tests and the residual tolerance they support: the stride
// map is accurate to about rtol, so F = P - x cannot be resolved much below it.
LimitCycleProblemOptions SlopeOptions() {
  LimitCycleProblemOptions o;
  o.parameter = "slope";
  o.stride_map.simulator.rtol = 1e-10;
  o.stride_map.simulator.atol = 1e-12;
  return o;
}
constexpr double kResidualTol = 1e-9;

TEST(LimitCycleContinuation, RimlessWheelFollowsTheClosedFormAcrossSlope) {
  auto model = BuiltinModels().Create("rimless_wheel");
  LimitCycleProblem problem(*model, SlopeOptions());
  EXPECT_EQ(problem.UnknownNames(), std::vector<std::string>{"dtheta"});
  const Eigen::VectorXd p = model->DefaultParameters();
  const double alpha = p(1), g = p(2), l = p(3);
  ContinuationOptions o;
  o.target = 0.3;
  o.residual_tolerance = kResidualTol;
  o.max_step = 0.1;
  // Start from a guess 5% off the fixed point: the start correction finds the cycle.
  const Eigen::VectorXd guess = Eigen::VectorXd::Constant(1, 1.05 * RimlessOmega(0.08, alpha, g, l));
  const ContinuationResult r = Continue(problem, guess, 0.08, o);
  ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
  ASSERT_GE(r.branch.points.size(), 4u);
  const double mu = std::pow(std::cos(2 * alpha), 2);  // 0.5 for alpha = pi/8
  for (const BranchPoint& pt : r.branch.points) {
    const double omega = RimlessOmega(pt.parameter, alpha, g, l);
    // |x - x*| <= |F| / (1 - mu) at a contraction with multiplier mu, plus integration error.
    EXPECT_NEAR(pt.x(0), omega, kResidualTol / (1 - mu) + 1e-8) << "slope " << pt.parameter;
    ASSERT_EQ(pt.multipliers.size(), 1);
    EXPECT_NEAR(pt.multipliers(0).real(), mu, 1e-6);
    EXPECT_EQ(pt.multipliers(0).imag(), 0);
    EXPECT_TRUE(pt.stable);
    // The section state: theta = slope - alpha, dtheta = x.
    ASSERT_EQ(pt.data.state.size(), 2);
    EXPECT_NEAR(pt.data.state(0), pt.parameter - alpha, 1e-15);
    EXPECT_EQ(pt.data.state(1), pt.x(0));
    // Speed = stride length 2 l sin(alpha) / stride time.
    // One value per stride output of the model, by name.
    ASSERT_EQ(pt.data.outputs.size(), model->num_outputs());
    const double stride_time = Out(r.branch, pt.data, "stride_time");
    EXPECT_GT(stride_time, 0);
    EXPECT_NEAR(Out(r.branch, pt.data, "step_length"), 2 * l * std::sin(alpha), 1e-12);
    EXPECT_NEAR(Out(r.branch, pt.data, "speed") * stride_time, 2 * l * std::sin(alpha), 1e-12);
  }
  EXPECT_EQ(r.branch.points.back().parameter, 0.3);
  EXPECT_TRUE(r.branch.bifurcations.empty());
  EXPECT_GT(r.counters.problem_work, 0);
}

TEST(LimitCycleContinuation, FloquetMultipliersAreThoseOfAFreshComputeFloquetBitForBit) {
  // kFloquet keeps one FloquetCalculator (and its sensitivity memory) for every step: each
  // point's multipliers must be exactly those of a one-shot ComputeFloquet on a fresh map there.
  auto model = BuiltinModels().Create("rimless_wheel");
  LimitCycleProblemOptions lo = SlopeOptions();
  lo.multipliers = LimitCycleMultipliers::kFloquet;
  lo.floquet.method = FloquetMethod::kExact;
  LimitCycleProblem problem(*model, lo);
  const Eigen::VectorXd p = model->DefaultParameters();
  ContinuationOptions o;
  o.target = 0.12;
  o.residual_tolerance = kResidualTol;
  o.max_step = 0.02;
  const Eigen::VectorXd guess =
      Eigen::VectorXd::Constant(1, RimlessOmega(0.08, p(1), p(2), p(3)));
  const ContinuationResult r = Continue(problem, guess, 0.08, o);
  ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
  ASSERT_GE(r.branch.points.size(), 3u);
  for (const BranchPoint& pt : r.branch.points) {
    StrideMap map(*model, lo.stride_map);
    const FloquetResult f = ComputeFloquet(map, problem.SectionState(pt.x, pt.parameter),
                                           model->DefaultDiscreteState(),
                                           problem.Parameters(pt.parameter), lo.floquet);
    ASSERT_TRUE(f.ok()) << f.message;
    const std::vector<std::complex<double>> mu = f.NonTrivial();
    ASSERT_EQ(pt.multipliers.size(), static_cast<Eigen::Index>(mu.size()));
    for (size_t i = 0; i < mu.size(); ++i) {
      EXPECT_EQ(pt.multipliers(static_cast<Eigen::Index>(i)), mu[i]) << "slope " << pt.parameter;
    }
    EXPECT_NEAR(pt.multipliers(0).real(), std::pow(std::cos(2 * p(1)), 2), 1e-6);
  }
}

TEST(LimitCycleContinuation, RimlessWheelLosesTheBranchWhereItStopsRolling) {
  // Below slope gamma_c the rolling fixed point cannot pass over the top of the spoke
  // (dtheta+ < sqrt(2 (g/l)(1 - cos(slope - alpha)))): the stride fails and the branch ends there.
  auto model = BuiltinModels().Create("rimless_wheel");
  LimitCycleProblem problem(*model, SlopeOptions());
  const Eigen::VectorXd p = model->DefaultParameters();
  const double alpha = p(1), g = p(2), l = p(3);
  auto excess = [&](double s) {
    return RimlessOmega(s, alpha, g, l) - std::sqrt(2 * (g / l) * (1 - std::cos(s - alpha)));
  };
  double lo = 0.01, hi = 0.08;  // bisection for gamma_c (about 0.0682 for alpha = pi/8)
  for (int i = 0; i < 100; ++i) (excess(0.5 * (lo + hi)) > 0 ? hi : lo) = 0.5 * (lo + hi);
  const double gamma_c = 0.5 * (lo + hi);
  ContinuationOptions o;
  o.target = 0.01;
  o.residual_tolerance = kResidualTol;
  o.min_step = 1e-6;
  const ContinuationResult r =
      Continue(problem, Eigen::VectorXd::Constant(1, RimlessOmega(0.08, alpha, g, l)), 0.08, o);
  EXPECT_EQ(r.status, ContinuationStatus::kLostBranch) << r.message;
  EXPECT_THAT(r.message, HasSubstr("cannot be evaluated"));
  const double last = r.branch.points.back().parameter;
  EXPECT_GT(last, gamma_c);
  // Within a few minimum steps (in arclength; d dtheta / d slope is about 6 there) of gamma_c.
  EXPECT_LT(last - gamma_c, 1e-5);
}

class SimplestWalkerBranch : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = BuiltinModels().Create("simplest_walker").release();
    problem_ = new LimitCycleProblem(*model_, SlopeOptions());
    ContinuationOptions o;
    o.residual_tolerance = kResidualTol;
    o.max_step = 0.02;
    // From Garcia's stable gait at slope 0.009 down to 0.002 (where no published guess is
    // needed), then the branch of the brief: from 0.002 upward, past the period doubling.
    o.target = 0.002;
    down_ = new ContinuationResult(
        Continue(*problem_, problem_->FreeCoordinates(model_->DefaultContinuousState()), 0.009, o));
    o.target = 0.017;
    up_ = new ContinuationResult(Continue(*problem_, down_->branch.points.back().x, 0.002, o));
  }
  static void TearDownTestSuite() {
    delete up_;
    delete down_;
    delete problem_;
    delete model_;
  }
  static HybridModel* model_;
  static LimitCycleProblem* problem_;
  static ContinuationResult* down_;
  static ContinuationResult* up_;
};
HybridModel* SimplestWalkerBranch::model_ = nullptr;
LimitCycleProblem* SimplestWalkerBranch::problem_ = nullptr;
ContinuationResult* SimplestWalkerBranch::down_ = nullptr;
ContinuationResult* SimplestWalkerBranch::up_ = nullptr;

TEST_F(SimplestWalkerBranch, StartsOnGarciasPublishedGait) {
  ASSERT_EQ(down_->status, ContinuationStatus::kReachedEnd) << down_->message;
  const BranchPoint& start = down_->branch.points.front();
  EXPECT_EQ(start.parameter, 0.009);
  // Garcia et al. 1998: theta* = 0.20031090049483, dtheta* = -0.19983247291764 at slope 0.009.
  EXPECT_NEAR(start.x(0), 0.20031090049483, 1e-8);
  EXPECT_NEAR(start.x(1), -0.19983247291764, 1e-8);
  EXPECT_TRUE(start.stable);
  // The full section state completes phi = 2 theta.
  EXPECT_NEAR(start.data.state(2), 2 * start.x(0), 1e-15);
}

TEST_F(SimplestWalkerBranch, LosesStabilityByPeriodDoublingNearSlope0151) {
  ASSERT_EQ(up_->status, ContinuationStatus::kReachedEnd) << up_->message;
  const Branch& b = up_->branch;
  EXPECT_EQ(b.points.front().parameter, 0.002);
  EXPECT_EQ(b.points.back().parameter, 0.017);
  ASSERT_EQ(b.bifurcations.size(), 1u);
  const Bifurcation& pd = b.bifurcations[0];
  EXPECT_EQ(pd.type, BifurcationType::kPeriodDoubling);
  EXPECT_TRUE(pd.located);
  // Garcia et al. 1998: period doubling at slope ~0.0151 (this model gives 0.0150884).
  EXPECT_GT(pd.parameter, 0.0150);
  EXPECT_LT(pd.parameter, 0.0154);
  EXPECT_LT(pd.parameter_high - pd.parameter_low, 1e-8);
  ASSERT_EQ(pd.multipliers.size(), 2);
  EXPECT_NEAR(pd.multipliers(0).real(), -1, 1e-6);
  // Stable below, unstable above; the branch goes on past it.
  int unstable_after = 0;
  for (const BranchPoint& p : b.points) {
    if (p.parameter < pd.parameter) {
      EXPECT_TRUE(p.stable) << "slope " << p.parameter;
    } else {
      EXPECT_FALSE(p.stable) << "slope " << p.parameter;
      EXPECT_GT(p.MaxAbsMultiplier(), 1);
      ++unstable_after;
    }
  }
  EXPECT_GE(unstable_after, 2);
}

TEST_F(SimplestWalkerBranch, EveryPointIsAPeriodicGaitWithItsStrideTimeAndSpeed) {
  Simulator sim(*model_, SlopeOptions().stride_map.simulator);
  for (const BranchPoint& p : up_->branch.points) {
    const Eigen::VectorXd y0 = problem_->SectionState(p.x, p.parameter);
    const SimulationResult s =
        sim.Simulate(y0, model_->DefaultDiscreteState(), problem_->Parameters(p.parameter), 1);
    ASSERT_TRUE(s.ok()) << s.message;
    EXPECT_LT((s.y_final - y0).lpNorm<Eigen::Infinity>(), 2 * kResidualTol) << p.parameter;
    const double stride_time = Out(up_->branch, p.data, "stride_time");
    EXPECT_NEAR(stride_time, s.StrideEndTime(0), 1e-12);
    // Stride length 2 sin(theta-) with theta- = -theta+: speed = 2 sin(theta*) / stride time.
    EXPECT_NEAR(Out(up_->branch, p.data, "speed"), 2 * std::sin(p.x(0)) / stride_time, 1e-9);
    EXPECT_GT(stride_time, 3.8);  // the long-period gait: about 3.8..3.9
    EXPECT_LT(stride_time, 4.0);
  }
  EXPECT_GT(up_->counters.problem_work, 0);
}

TEST_F(SimplestWalkerBranch, MultipliersAgreeWithExactFloquetMultipliers) {
  // Independent check of the multipliers taken from the continuation's finite-difference Jacobian:
  // the cycles layer's exact ones (CVODES sensitivities + saltation matrices).
  StrideMap map(*model_, SlopeOptions().stride_map);
  FloquetOptions exact;
  exact.method = FloquetMethod::kExact;
  for (const BranchPoint& p : up_->branch.points) {
    const FloquetResult f = ComputeFloquet(map, problem_->SectionState(p.x, p.parameter),
                                           model_->DefaultDiscreteState(),
                                           problem_->Parameters(p.parameter), exact);
    ASSERT_TRUE(f.ok()) << f.message;
    const std::vector<std::complex<double>> mu = f.NonTrivial();
    ASSERT_EQ(mu.size(), 2u);
    for (size_t i = 0; i < 2; ++i) {
      EXPECT_NEAR(std::abs(p.multipliers(static_cast<Eigen::Index>(i)) - mu[i]), 0, 1e-5)
          << "slope " << p.parameter << " multiplier " << i;
    }
    EXPECT_EQ(p.stable, f.stable);
  }
}

TEST_F(SimplestWalkerBranch, ExactJacobianLocatesTheSamePeriodDoubling) {
  LimitCycleProblemOptions lo = SlopeOptions();
  lo.jacobian = LimitCycleJacobian::kExact;
  LimitCycleProblem exact(*model_, lo);
  ContinuationOptions o;
  o.residual_tolerance = kResidualTol;
  o.max_step = 0.02;
  o.target = 0.0155;
  const BranchPoint& start = up_->branch.points[up_->branch.points.size() / 2];
  const ContinuationResult r = Continue(exact, start.x, start.parameter, o);
  ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
  ASSERT_EQ(r.branch.bifurcations.size(), 1u);
  EXPECT_NEAR(r.branch.bifurcations[0].parameter, up_->branch.bifurcations[0].parameter, 1e-7);
}

TEST(LimitCycleContinuation, PassiveBipedAcrossSlopeFromOneDegree) {
  // Remy's passive dynamic biped from its default slope of 1 degree to 3 degrees: stable
  // throughout; checked point by point against the cycles layer's exact Floquet multipliers and
  // for periodicity by an independent stride.
  if (!BuiltinModels().Contains("passive_biped")) {
    GTEST_SKIP() << "passive_biped is not registered in this tree (it comes with lib/multibody)";
  }
  auto model = BuiltinModels().Create("passive_biped");
  LimitCycleProblem problem(*model, SlopeOptions());
  const double one_degree = M_PI / 180;
  const CycleResult start = problem.FindCycle(model->DefaultContinuousState(), one_degree);
  ASSERT_TRUE(start.converged()) << start.message;
  ContinuationOptions o;
  o.target = 3 * one_degree;
  o.residual_tolerance = kResidualTol;
  o.max_step = 0.05;
  const ContinuationResult r =
      Continue(problem, problem.FreeCoordinates(start.state), one_degree, o);
  ASSERT_EQ(r.status, ContinuationStatus::kReachedEnd) << r.message;
  EXPECT_GE(r.branch.points.size(), 3u);
  EXPECT_TRUE(r.branch.bifurcations.empty());
  StrideMap map(*model, SlopeOptions().stride_map);
  FloquetOptions exact;
  exact.method = FloquetMethod::kExact;
  for (const BranchPoint& p : r.branch.points) {
    const Eigen::VectorXd y = problem.SectionState(p.x, p.parameter);
    const StrideResult s = map.Apply(y, model->DefaultDiscreteState(), problem.Parameters(p.parameter));
    ASSERT_TRUE(s.ok()) << s.message;
    EXPECT_LT((s.y_end - s.y_start).lpNorm<Eigen::Infinity>(), 2 * kResidualTol);
    EXPECT_NEAR(Out(r.branch, p.data, "stride_time"), s.stride_time, 1e-12);
    const FloquetResult f =
        ComputeFloquet(map, y, model->DefaultDiscreteState(), problem.Parameters(p.parameter), exact);
    ASSERT_TRUE(f.ok()) << f.message;
    EXPECT_NEAR(p.MaxAbsMultiplier(), f.max_abs, 1e-5) << "slope " << p.parameter;
    EXPECT_TRUE(p.stable);
    EXPECT_TRUE(f.stable);
  }
}

TEST(LimitCycleProblem, RejectsUnknownNames) {
  auto model = BuiltinModels().Create("simplest_walker");
  LimitCycleProblemOptions o;
  o.parameter = "slop";
  EXPECT_THAT([&] { LimitCycleProblem(*model, o); },
              ::testing::ThrowsMessage<UnknownName>(HasSubstr("unknown parameter 'slop'")));
  o.parameter = "";
  EXPECT_THAT([&] { LimitCycleProblem(*model, o); },
              ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("parameter is empty")));
  o.parameter = "slope";
  o.stride_map.free_states = std::vector<std::string>{"theta", "dtheta"};
  o.stride_map.periodic_states = std::vector<std::string>{"theta"};
  EXPECT_THAT([&] { LimitCycleProblem(*model, o); },
              ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("2 free but 1 periodic")));
}

}  // namespace
}  // namespace hybridgait
