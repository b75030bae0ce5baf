// Floquet multipliers: closed forms, exact (sensitivities + saltation) against finite differences,
// independence of the section, the flow-direction multiplier, failure statuses.
#include "hybridgait/cycles/floquet.h"

#include <cmath>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "builtin_models.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/poincare/stride_derivatives.h"
#include "test_models.h"

namespace hybridgait {
namespace {

using cycles_test::AlternatingWheel;
using cycles_test::Hopf;
using cycles_test::RimlessWheel;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

FloquetResult Floquet(StrideMap& map, const Eigen::VectorXd& y, const Eigen::VectorXd& z,
                      FloquetMethod method, const Eigen::VectorXd& p) {
  FloquetOptions o;
  o.method = method;
  return ComputeFloquet(map, y, z, p, o);
}

// Exact and finite-difference monodromy matrices (and stride-time gradients) agree to ~1e-6 at
// seeded random states around each model's cycle: the sensitivities and saltation matrices are the
// derivative of the stride map that the simulator computes.
TEST(FloquetProperty, ExactMonodromyMatchesFiniteDifferencesOnEveryModel) {
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> u(-1, 1);
  struct Case {
    const HybridModel* model;
    Eigen::VectorXd y, z, p;
    Eigen::VectorXd spread;  // random offset scale per state
  };
  const auto walker = BuiltinModels().Create("simplest_walker");
  const auto wheel = BuiltinModels().Create("rimless_wheel");
  const auto ball = BuiltinModels().Create("bouncing_ball");
  const RimlessWheel free_wheel(/*pin_theta=*/false);
  const AlternatingWheel alt0(0), alt1(1);
  const Hopf hopf;
  std::vector<Case> cases;
  cases.push_back({walker.get(), walker->DefaultContinuousState(), walker->DefaultDiscreteState(),
                   walker->DefaultParameters(), Eigen::Vector4d(2e-3, 2e-3, 0, 0)});
  cases.push_back({wheel.get(), Eigen::Vector2d(0, 1.4), Eigen::VectorXd(),
                   wheel->DefaultParameters(), Eigen::Vector2d(0, 0.3)});
  cases.push_back({ball.get(), Eigen::Vector2d(0, 3.0), Eigen::VectorXd(),
                   ball->DefaultParameters(), Eigen::Vector2d(0, 1.0)});
  cases.push_back({&free_wheel, Eigen::Vector2d(0.08 - M_PI / 8, 1.5), Eigen::VectorXd(),
                   free_wheel.DefaultParameters(), Eigen::Vector2d(0.05, 0.2)});
  cases.push_back({&alt0, Eigen::Vector2d(0, 1.5), alt0.DefaultDiscreteState(),
                   alt0.DefaultParameters(), Eigen::Vector2d(0, 0.3)});
  cases.push_back({&alt1, Eigen::Vector2d(0, 1.5), alt1.DefaultDiscreteState(),
                   alt1.DefaultParameters(), Eigen::Vector2d(0, 0.3)});
  cases.push_back({&hopf, Eigen::Vector2d(1.0, 0), Eigen::VectorXd(), hopf.DefaultParameters(),
                   Eigen::Vector2d(0.3, 0)});
  for (const Case& c : cases) {
    StrideMap map(*c.model);
    for (int trial = 0; trial < 3; ++trial) {
      Eigen::VectorXd y = c.y;
      for (int i = 0; i < y.size(); ++i) y[i] += c.spread[i] * u(rng);
      SCOPED_TRACE(c.model->name() + " trial " + std::to_string(trial));
      const FloquetResult ex = Floquet(map, y, c.z, FloquetMethod::kExact, c.p);
      const FloquetResult fd = Floquet(map, y, c.z, FloquetMethod::kFiniteDifference, c.p);
      ASSERT_TRUE(ex.ok()) << ex.message;
      ASSERT_TRUE(fd.ok()) << fd.message;
      const double scale = std::max(1.0, fd.monodromy.cwiseAbs().maxCoeff());
      EXPECT_LE((ex.monodromy - fd.monodromy).cwiseAbs().maxCoeff(), 1e-6 * scale)
          << "exact\n" << ex.monodromy << "\nfd\n" << fd.monodromy;
      const double tscale = std::max(1.0, fd.stride_time_gradient.cwiseAbs().maxCoeff());
      EXPECT_LE((ex.stride_time_gradient - fd.stride_time_gradient).cwiseAbs().maxCoeff(),
                1e-6 * tscale);
      ASSERT_EQ(ex.multipliers.size(), static_cast<size_t>(c.model->ny()));
      for (size_t k = 0; k < ex.multipliers.size(); ++k) {
        EXPECT_EQ(ex.multipliers[k].kind, fd.multipliers[k].kind);
        EXPECT_LE(std::abs(ex.multipliers[k].value - fd.multipliers[k].value), 1e-6 * scale);
      }
    }
  }
}

// The bouncing ball's bounce map v' = e v: multiplier e exactly, whatever v.
TEST(FloquetClosedForm, BouncingBallMultiplierIsTheRestitution) {
  const auto ball = BuiltinModels().Create("bouncing_ball");
  StrideMap map(*ball);
  Eigen::VectorXd p = ball->DefaultParameters();
  const double e = p[ball->parameters().IndexOf("e")];
  for (FloquetMethod m : {FloquetMethod::kExact, FloquetMethod::kFiniteDifference}) {
    const FloquetResult r = Floquet(map, Eigen::Vector2d(0, 4.0), Eigen::VectorXd(), m, p);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_EQ(r.multipliers.size(), 2u);
    EXPECT_NEAR(r.multipliers[0].value.real(), e, m == FloquetMethod::kExact ? 1e-10 : 1e-6);
    EXPECT_EQ(r.multipliers[1].kind, MultiplierKind::kSectionDependent);
    // Flight time 2 v / g: dT/dv = 2/g.
    EXPECT_NEAR(r.stride_time_gradient[0], 2 / p[ball->parameters().IndexOf("g")], 1e-6);
  }
}

// cos^2(2 alpha) at the closed-form fixed point; exact beats central differences, and is good to
// 1e-10 at the default tolerances (the event is relocated on the sensitivity trajectory).
TEST(FloquetClosedForm, RimlessWheelExactIsMoreAccurateThanFiniteDifferences) {
  const auto wheel = BuiltinModels().Create("rimless_wheel");
  StrideMap map(*wheel);
  const Eigen::VectorXd p = wheel->DefaultParameters();
  const double a = p[1], s = p[0], g = p[2], l = p[3];
  const double omega = std::sqrt(4 * (g / l) * std::sin(a) * std::sin(s)) / std::tan(2 * a);
  const double lambda = std::pow(std::cos(2 * a), 2);
  const Eigen::Vector2d y(0, omega);
  const FloquetResult ex = Floquet(map, y, Eigen::VectorXd(), FloquetMethod::kExact, p);
  const FloquetResult fd = Floquet(map, y, Eigen::VectorXd(), FloquetMethod::kFiniteDifference, p);
  ASSERT_TRUE(ex.ok() && fd.ok());
  const double err_ex = std::abs(ex.max_abs - lambda), err_fd = std::abs(fd.max_abs - lambda);
  EXPECT_LT(err_ex, 1e-10);
  EXPECT_LT(err_fd, 1e-6);
  EXPECT_LT(err_ex, err_fd);
  EXPECT_EQ(ex.strides_simulated, 1);  // exact: the stride itself, then sensitivities
  EXPECT_EQ(fd.strides_simulated, 3);  // fd: plus one pair per section coordinate
  EXPECT_THAT(ex.coordinates, ::testing::ElementsAre("dtheta"));
  EXPECT_TRUE(ex.stable);
}

// Hopf normal form: multiplier exp(-4 pi mu / omega) of the unit circle.
TEST(FloquetClosedForm, HopfOscillator) {
  const Hopf hopf;
  StrideMap map(hopf);
  for (double mu : {0.05, 0.1, 0.2}) {
    Eigen::Vector2d p(mu, 1.0);
    const FloquetResult r =
        Floquet(map, Eigen::Vector2d(1.0, 0.0), Eigen::VectorXd(), FloquetMethod::kExact, p);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_NEAR(r.max_abs, std::exp(-4 * M_PI * mu), 1e-9);
    EXPECT_NEAR(r.stride_time_gradient[0], 0.0, 1e-9);  // isochronous
  }
}

// Two events per stride: the section after either touchdown gives the same multiplier,
// cos^2(2a) cos^2(2b), and the fixed points found by the search are the closed-form ones.
TEST(FloquetProperty, MultipliersDoNotDependOnWhereTheSectionIsTaken) {
  const double s = 0.1, a = 0.35, b = 0.4;
  const double lambda = AlternatingWheel::Multiplier(a, b);
  for (int end : {0, 1}) {
    const AlternatingWheel model(end, s, a, b);
    for (FloquetMethod m : {FloquetMethod::kExact, FloquetMethod::kFiniteDifference}) {
      CycleOptions o;
      o.floquet.method = m;
      o.stride_map.simulator.rtol = 1e-12;  // a 1e-9 check of the fixed point over two segments
      o.stride_map.simulator.atol = 1e-14;
      const CycleResult c = FindCycle(model, Eigen::Vector2d(0, 2.0), model.DefaultDiscreteState(),
                                      model.DefaultParameters(), o);
      SCOPED_TRACE("section after event " + std::to_string(end) + ", " + ToString(m));
      ASSERT_TRUE(c.converged()) << c.message;
      EXPECT_NEAR(c.state[1], AlternatingWheel::FixedPoint(end, s, a, b), 1e-9);
      ASSERT_EQ(c.events.size(), 2);  // two touchdowns per stride
      ASSERT_TRUE(c.floquet.ok()) << c.floquet.message;
      const auto nt = c.floquet.NonTrivial();
      ASSERT_EQ(nt.size(), 1u);
      EXPECT_NEAR(nt[0].real(), lambda, m == FloquetMethod::kExact ? 1e-9 : 1e-6);
    }
  }
}

// With every state free and nothing dependent, the section coordinates contain the flow
// direction: the stride map is constant along the flow, so its multiplier there is 0 (the
// default), or the classical 1 of the fixed-period monodromy on request; marked as trivial either
// way, and the gait's multiplier is the same in both.
TEST(FloquetProperty, FlowDirectionMultiplierWhereTheSectionDoesNotRemoveIt) {
  const RimlessWheel model(/*pin_theta=*/false);
  const Eigen::VectorXd p = model.DefaultParameters();
  const double omega = RimlessWheel::FixedPoint(p[0], p[1]);
  const double lambda = RimlessWheel::Multiplier(p[1]);
  // The all-free search finds the same cycle (theta is pinned by the jump map itself).
  const CycleResult c = FindCycle(model, Eigen::Vector2d(p[0] - p[1] + 0.01, 1.3),
                                  Eigen::VectorXd(), p);
  ASSERT_TRUE(c.converged()) << c.message;
  EXPECT_NEAR(c.state[1], omega, 1e-9);
  EXPECT_NEAR(c.state[0], p[0] - p[1], 1e-12);
  StrideMap map(model);
  for (FloquetMethod m : {FloquetMethod::kExact, FloquetMethod::kFiniteDifference}) {
    for (FlowMultiplier fm : {FlowMultiplier::kStrideMap, FlowMultiplier::kFixedPeriod}) {
      FloquetOptions o;
      o.method = m;
      o.flow_multiplier = fm;
      const FloquetResult r = ComputeFloquet(map, c.state, Eigen::VectorXd(), p, o);
      ASSERT_TRUE(r.ok()) << r.message;
      ASSERT_EQ(r.multipliers.size(), 2u);
      EXPECT_EQ(r.multipliers[0].kind, MultiplierKind::kNonTrivial);
      EXPECT_NEAR(r.multipliers[0].value.real(), lambda, 1e-6);
      EXPECT_EQ(r.multipliers[1].kind, MultiplierKind::kFlowDirection);
      EXPECT_NEAR(r.multipliers[1].value.real(), fm == FlowMultiplier::kStrideMap ? 0.0 : 1.0,
                  1e-6)
          << ToString(fm);
      EXPECT_TRUE(r.stable);  // the flow multiplier does not count
      EXPECT_NEAR(r.max_abs, lambda, 1e-6);
    }
  }
  EXPECT_STREQ(ToString(FlowMultiplier::kStrideMap), "stride_map");
  EXPECT_STREQ(ToString(FlowMultiplier::kFixedPeriod), "fixed_period");
}

TEST(FloquetStatuses, FailedStrideAndBadOptions) {
  const auto wheel = BuiltinModels().Create("rimless_wheel");
  StrideMap map(*wheel);
  const FloquetResult r = Floquet(map, Eigen::Vector2d(0, -1.0), Eigen::VectorXd(),
                                  FloquetMethod::kExact, wheel->DefaultParameters());
  EXPECT_EQ(r.status, FloquetStatus::kStrideFailed);
  EXPECT_THAT(r.message, HasSubstr("t_max"));
  FloquetOptions o;
  o.relative_step = 0.5;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("relative_step = 0.5"));
  EXPECT_THAT([&] { ComputeFloquet(map, Eigen::Vector2d(0, 1), Eigen::VectorXd(),
                                   wheel->DefaultParameters(), o); },
              ThrowsMessage<InvalidArgument>(HasSubstr("FloquetOptions: relative_step")));
  EXPECT_EQ(ParseFloquetMethod("exact"), FloquetMethod::kExact);
  EXPECT_EQ(ParseFloquetMethod("fd"), FloquetMethod::kFiniteDifference);
  EXPECT_THAT([] { ParseFloquetMethod("ex"); },
              ThrowsMessage<UnknownName>(HasSubstr("unknown Floquet method 'ex'; known: fd, exact")));
  StrideSensitivity sens(*wheel, SimulatorOptions{});
  StrideDerivatives d;
  const StrideResult failed = map.Apply(Eigen::Vector2d(0, -1.0), Eigen::VectorXd(),
                                        wheel->DefaultParameters());
  EXPECT_THAT([&] { sens.Compute(failed, &d); },
              ThrowsMessage<InvalidArgument>(HasSubstr("did not complete")));
}

}  // namespace
}  // namespace hybridgait
