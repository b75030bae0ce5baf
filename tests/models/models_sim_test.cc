// Reference tests of the built-in models through hybridgait::Simulator: published numbers (Garcia
// et al. 1998), closed forms (rimless wheel return map and stride time, bouncing-ball impact times)
// and invariants (energy along the flow), with tolerances tied to the integrator's rtol.
#include <cmath>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "bouncing_ball/bouncing_ball.h"
#include "builtin_models.h"
#include "../support/forwarding_model.h"
#include "../support/same_simulation.h"
#include "hybridgait/sim/simulator.h"
#include "rimless_wheel/rimless_wheel.h"
#include "simplest_walker/simplest_walker.h"

namespace hybridgait {
namespace {

using Vec = Eigen::VectorXd;

// ---------------------------------------------------------------------------------------------
// Every registered model: one stride from its default state ends at a state on the guard of the
// stride-ending event and lands on the declared Poincare section.

class ModelStride : public ::testing::TestWithParam<std::string> {};

TEST_P(ModelStride, OneStrideFromTheDefaultStateEndsOnTheGuardAndLandsOnTheSection) {
  const auto model = BuiltinModels().Create(GetParam());
  Simulator sim(*model);
  const Vec y0 = model->DefaultContinuousState(), z0 = model->DefaultDiscreteState(),
            p = model->DefaultParameters();
  const SimulationResult r = sim.Simulate(y0, z0, p, 1);
  ASSERT_EQ(r.status, SimulationStatus::kCompleted) << r.message;
  ASSERT_EQ(r.strides, 1);
  ASSERT_GE(r.events.size(), 1);
  const int last = r.events.size() - 1;
  EXPECT_TRUE(r.events[last].ends_stride);
  const int event = r.events[last].event;
  Vec zbuf = z0.size() > 0 ? z0 : Vec::Zero(1);
  const Vec y_minus = r.events.y_minus(last), y_plus = r.events.y_plus(last);
  Vec g(model->ne());
  model->EventFunctions(r.events[last].time, y_minus.data(), zbuf.data(), p.data(), g.data());
  EXPECT_NEAR(g[event], 0.0, 1e-8) << "the located event is off its guard";
  EXPECT_TRUE(model->EventActive(event, r.events[last].time, y_minus.data(), zbuf.data(), p.data()));
  Vec completed(model->ny());
  model->CompleteSection(y_plus.data(), zbuf.data(), p.data(), completed.data());
  EXPECT_LE((completed - y_plus).cwiseAbs().maxCoeff(), 1e-12 * (1 + y_plus.cwiseAbs().maxCoeff()))
      << "post-event state " << y_plus.transpose() << " is off the section";
  EXPECT_EQ(r.y_final, y_plus);

  // At this physical event state the Jet jump Jacobian agrees with central differences.
  const int ny = model->ny();
  Eigen::MatrixXd jac(ny, ny), fd(ny, ny);
  Vec yp_jet(ny), zp(zbuf.size()), fp(ny), fm(ny);
  model->JumpJacobian(event, r.events[last].time, y_minus.data(), zbuf.data(), p.data(),
                      yp_jet.data(), zp.data(), jac.data());
  EXPECT_LE((yp_jet - y_plus).cwiseAbs().maxCoeff(), 1e-14 * (1 + y_plus.cwiseAbs().maxCoeff()));
  for (int j = 0; j < ny; ++j) {
    const double h = 1e-5 * (1.0 + std::abs(y_minus[j]));
    Vec xp = y_minus, xm = y_minus;
    xp[j] += h;
    xm[j] -= h;
    model->JumpMap(event, 0.0, xp.data(), zbuf.data(), p.data(), fp.data(), zp.data());
    model->JumpMap(event, 0.0, xm.data(), zbuf.data(), p.data(), fm.data(), zp.data());
    fd.col(j) = (fp - fm) / (xp[j] - xm[j]);
  }
  ASSERT_TRUE(fd.allFinite()) << "jump map not finite next to the simulated event state";
  const double scale = std::max(1.0, fd.cwiseAbs().maxCoeff());
  EXPECT_LE((jac - fd).cwiseAbs().maxCoeff(), 1e-6 * scale) << "Jet:\n" << jac << "\nfd:\n" << fd;
}

std::string ParamName(const ::testing::TestParamInfo<std::string>& info) { return info.param; }
// Dormand-Prince calls the model's BoundFlow (ModelImpl's flow with z and p bound) rather than
// FlowMap through the simulator's callback, which tests every value; a forwarding model has no
// BoundFlow and takes the callback. The same arithmetic either way: the same stride bit for bit.
TEST_P(ModelStride, DormandPrinceOnTheBoundFlowGivesTheStrideOfFlowMap) {
  const auto model = BuiltinModels().Create(GetParam());
  ASSERT_NE(model->BoundFlow(), nullptr);
  const testing::ForwardingModel plain(*model);
  SimulatorOptions o;
  o.method = IntegratorMethod::kDopri5;
  Simulator bound(*model, o), called(plain, o);
  const Vec y0 = model->DefaultContinuousState(), z0 = model->DefaultDiscreteState(),
            p = model->DefaultParameters();
  const SimulationResult a = bound.Simulate(y0, z0, p, 1), b = called.Simulate(y0, z0, p, 1);
  ASSERT_EQ(a.status, SimulationStatus::kCompleted) << a.message;
  testing::ExpectSameSimulation(a, b);
}

INSTANTIATE_TEST_SUITE_P(Builtin, ModelStride, ::testing::ValuesIn(BuiltinModels().Names()),
                         ParamName);

const IntegratorMethod kMethods[] = {IntegratorMethod::kAdams, IntegratorMethod::kBdf,
                                     IntegratorMethod::kDopri5};

// ---------------------------------------------------------------------------------------------
// Every registered model and integrator: two strides sampled every 0.01 (the path of `simulate
// --out` and `animate`, where each sample is one integrator call and a stride may end exactly on
// a sample time, as the quadruped's clock-driven stride end does) complete as the unsampled run
// does, at the same events and the same final state: samples only read the trajectory.

class SampledStrides
    : public ::testing::TestWithParam<std::tuple<std::string, IntegratorMethod>> {};

TEST_P(SampledStrides, TwoSampledStridesFollowTheUnsampledTrajectory) {
  const auto model = BuiltinModels().Create(std::get<0>(GetParam()));
  SimulatorOptions o;
  o.method = std::get<1>(GetParam());
  const Vec y0 = model->DefaultContinuousState(), z0 = model->DefaultDiscreteState(),
            p = model->DefaultParameters();
  Simulator plain_sim(*model, o);
  const SimulationResult plain = plain_sim.Simulate(y0, z0, p, 2);
  ASSERT_EQ(plain.status, SimulationStatus::kCompleted) << plain.message;
  o.output_interval = 0.01;
  Simulator sampled_sim(*model, o);
  const SimulationResult sampled = sampled_sim.Simulate(y0, z0, p, 2);
  ASSERT_EQ(sampled.status, SimulationStatus::kCompleted) << sampled.message;
  EXPECT_EQ(sampled.strides, 2);
  ASSERT_EQ(sampled.events.size(), plain.events.size());
  // CVODE steps past a sample time and interpolates, and Dormand-Prince answers from its dense
  // output: the trajectories agree to far better than the tolerances.
  const double scale = 1 + plain.y_final.cwiseAbs().maxCoeff();
  EXPECT_LE((sampled.y_final - plain.y_final).cwiseAbs().maxCoeff(), 1e-6 * scale);
  EXPECT_NEAR(sampled.t_final, plain.t_final, 1e-6 * (1 + plain.t_final));
  for (int k = 0; k < plain.events.size(); ++k) {
    EXPECT_EQ(sampled.events[k].event, plain.events[k].event) << "event " << k;
    EXPECT_NEAR(sampled.events[k].time, plain.events[k].time, 1e-6 * (1 + plain.t_final));
  }
  // Samples from 0 to the end, in time order, at least one per interval.
  ASSERT_GE(sampled.samples.size(), 2);
  EXPECT_EQ(sampled.samples.t(0), 0.0);
  for (int k = 1; k < sampled.samples.size(); ++k) {
    ASSERT_GE(sampled.samples.t(k), sampled.samples.t(k - 1)) << "sample " << k;
    ASSERT_LE(sampled.samples.t(k) - sampled.samples.t(k - 1), 0.01 * (1 + 1e-9));
  }
  EXPECT_EQ(sampled.samples.t(sampled.samples.size() - 1), sampled.t_final);
}

std::string SampledName(
    const ::testing::TestParamInfo<std::tuple<std::string, IntegratorMethod>>& info) {
  return std::get<0>(info.param) + "_" + ToString(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(Builtin, SampledStrides,
                         ::testing::Combine(::testing::ValuesIn(BuiltinModels().Names()),
                                            ::testing::ValuesIn(kMethods)),
                         SampledName);

// ---------------------------------------------------------------------------------------------
// simplest_walker (Garcia et al. 1998).

using W = SimplestWalker;

Vec WalkerSection(double theta, double dtheta) {
  Vec y(4);
  y << theta, dtheta, 2 * theta, (1 - std::cos(2 * theta)) * dtheta;
  return y;
}

SimulatorOptions WithMethod(IntegratorMethod method, double rtol = 1e-10) {
  SimulatorOptions o;
  o.method = method;
  o.rtol = rtol;
  o.atol = 1e-2 * rtol;
  return o;
}

class SimplestWalkerSim : public ::testing::TestWithParam<IntegratorMethod> {};

TEST_P(SimplestWalkerSim, PublishedStableGaitReturnsToItselfAfterOneStride) {
  const W m;
  Simulator sim(m, WithMethod(GetParam()));
  const Vec p = Vec::Constant(1, 0.009), y0 = WalkerSection(W::kStableTheta, W::kStableDTheta);
  const SimulationResult r = sim.Simulate(y0, Vec(0), p, 1);
  ASSERT_EQ(r.status, SimulationStatus::kCompleted) << r.message;
  // The stride's heelstrike is its only event: no scuffing, no spurious event at the start.
  ASSERT_EQ(r.events.size(), 1);
  EXPECT_EQ(r.events[0].event, W::kHeelstrike);
  EXPECT_TRUE(r.events[0].ends_stride);
  EXPECT_LT(r.events.y_minus(0)[W::kTheta], 0);
  // Residual of the published point under this model, by converged RK4: 2.5e-10 in theta, 1.6e-10
  // in dtheta, 4.9e-10 in phi = 2 theta.
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.y_final[i], y0[i], 1e-9) << "state " << i;
  // Step length 2 sin(theta*) and a stride time of about 3.85 (the long-period gait).
  EXPECT_NEAR(m.StrideLength(r.events.y_minus(0).data(), nullptr, p.data()),
              2 * std::sin(W::kStableTheta), 1e-9);
  EXPECT_GT(r.events[0].time, 3.5);
  EXPECT_LT(r.events[0].time, 4.2);
}

TEST_P(SimplestWalkerSim, StableGaitKeepsWalkingWithOneHeelstrikePerStride) {
  const W m;
  Simulator sim(m, WithMethod(GetParam()));
  const Vec p = Vec::Constant(1, 0.009), y0 = WalkerSection(W::kStableTheta, W::kStableDTheta);
  const SimulationResult r = sim.Simulate(y0, Vec(0), p, 10);
  ASSERT_EQ(r.status, SimulationStatus::kCompleted) << r.message;
  ASSERT_EQ(r.events.size(), 10);
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(r.events[k].stride, k);
    EXPECT_NEAR(r.events.y_plus(k)[W::kTheta], y0[W::kTheta], 1e-8);
  }
}

TEST_P(SimplestWalkerSim, EnergyIsConservedAlongTheFlowAndLostAtHeelstrike) {
  const W m;
  for (const double rtol : {1e-8, 1e-10}) {
    SimulatorOptions o = WithMethod(GetParam(), rtol);
    o.output_interval = 0.05;
    Simulator sim(m, o);
    const Vec p = Vec::Constant(1, 0.009), y0 = WalkerSection(W::kStableTheta, W::kStableDTheta);
    const SimulationResult r = sim.Simulate(y0, Vec(0), p, 1);
    ASSERT_EQ(r.status, SimulationStatus::kCompleted) << r.message;
    const double e0 = *m.MechanicalEnergy(y0.data(), nullptr, p.data());
    const double t_event = r.events[0].time;
    double worst = 0;
    int checked = 0;
    for (int k = 0; k < r.samples.size(); ++k) {
      if (r.samples.t(k) > t_event) break;
      // The sample at the event time after the jump has the post-impact energy.
      if (r.samples.t(k) == t_event && k > 0 && r.samples.t(k - 1) == t_event) break;
      const Vec y = r.samples.y(k);
      worst = std::max(worst, std::abs(*m.MechanicalEnergy(y.data(), nullptr, p.data()) - e0));
      ++checked;
    }
    EXPECT_GT(checked, 70);
    // Measured: 2e-10 at rtol 1e-8, 3e-12 at rtol 1e-10.
    EXPECT_LT(worst, rtol) << "rtol " << rtol;
    const Vec y_minus = r.events.y_minus(0), y_plus = r.events.y_plus(0);
    const double e_minus = *m.MechanicalEnergy(y_minus.data(), nullptr, p.data());
    const double e_plus = *m.MechanicalEnergy(y_plus.data(), nullptr, p.data());
    EXPECT_NEAR(e_minus, e0, rtol);
    // The energy is measured from the stance foot, which steps down by StrideLength sin(slope) at
    // heelstrike; on the periodic gait the kinetic energy lost in the collision is exactly that
    // potential energy (the hip mass is 1).
    const double kinetic_loss = 0.5 * (y_minus[W::kDTheta] * y_minus[W::kDTheta] -
                                       y_plus[W::kDTheta] * y_plus[W::kDTheta]);
    const double step_down = m.StrideLength(y_minus.data(), nullptr, p.data()) * std::sin(0.009);
    EXPECT_GT(kinetic_loss, 0);
    EXPECT_NEAR(kinetic_loss, step_down, 1e-9);
    EXPECT_NEAR(e_plus, e0, 1e-9);
  }
}

TEST_P(SimplestWalkerSim, PublishedShortPeriodGaitReturnsToItselfLoosely) {
  const W m;
  Simulator sim(m, WithMethod(GetParam()));
  const Vec p = Vec::Constant(1, 0.009), y0 = WalkerSection(W::kUnstableTheta, W::kUnstableDTheta);
  SimulationResult r = sim.Simulate(y0, Vec(0), p, 1);
  double t_stop = 0;
  if (r.status == SimulationStatus::kGuardArmedPast) {
    // Known conflict between the model spec and the simulator's arming rule (see
    // models/simplest_walker/README.md, "Arming and the short-period gait"): on this gait the
    // stance leg passes the normal (theta = 0, the event is armed) while phi - 2 theta > 0, which
    // the simulator reads as "swing foot below ground". It is not: the guard is not the foot
    // clearance, which is 2 sin((phi - 2 theta)/2) sin(phi/2) and positive there. Check that, then
    // continue from that state (the event is then active from the start and the heelstrike is
    // located as usual).
    const Vec y = r.y_final;
    EXPECT_NEAR(y[W::kTheta], 0.0, 1e-6);
    const double g = y[W::kPhi] - 2 * y[W::kTheta];
    EXPECT_GT(g, 0);
    EXPECT_GT(2 * std::sin(g / 2) * std::sin(y[W::kPhi] / 2), 0) << "the foot is in the air";
    t_stop = r.t_final;
    r = sim.Simulate(y, Vec(0), p, 1);
  }
  ASSERT_EQ(r.status, SimulationStatus::kCompleted) << r.message;
  ASSERT_EQ(r.events.size(), 1);
  EXPECT_LT(r.events.y_minus(0)[W::kTheta], 0);
  // Unstable: the 14 published digits' round-off is amplified over the stride.
  // Residual of the published point under this model, by converged RK4: 6.4e-10 in theta.
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.y_final[i], y0[i], 1e-8) << "state " << i;
  // The short-period gait is the faster of the two (stride time about 3.1 against 3.9).
  EXPECT_LT(t_stop + r.events[0].time, 3.5);
}

std::string MethodName(const ::testing::TestParamInfo<IntegratorMethod>& info) {
  return ToString(info.param);
}
INSTANTIATE_TEST_SUITE_P(Integrators, SimplestWalkerSim, ::testing::ValuesIn(kMethods), MethodName);

// ---------------------------------------------------------------------------------------------
// rimless_wheel (Tedrake, citing Coleman 1998).

using RW = RimlessWheel;
constexpr double kPi = 3.14159265358979323846;

// Composite Simpson on n (even) intervals.
double Simpson(const std::function<double(double)>& f, double a, double b, int n) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += f(a + i * h) * (i % 2 == 1 ? 4 : 2);
  return s * h / 3;
}

// Stride time from the energy relation: dt = dtheta / sqrt(w^2 + 2 (g/l)(cos(slope - alpha) - cos theta)).
double RimlessStrideTime(double w, const std::array<double, 5>& p) {
  const double gl = p[RW::kG] / p[RW::kL], a = p[RW::kSlope] - p[RW::kAlpha],
               b = p[RW::kSlope] + p[RW::kAlpha];
  auto rate = [&](double th) { return 1.0 / std::sqrt(w * w + 2 * gl * (std::cos(a) - std::cos(th))); };
  return Simpson(rate, a, b, 4000);
}

class RimlessWheelSim : public ::testing::TestWithParam<IntegratorMethod> {};

TEST_P(RimlessWheelSim, OneStrideReproducesTheClosedFormReturnMapAndStrideTime) {
  const RW m;
  struct Case {
    double slope, alpha, g, l;
  };
  for (const double rtol : {1e-8, 1e-10}) {
    Simulator sim(m, WithMethod(GetParam(), rtol));
    for (const Case c : {Case{0.08, kPi / 8, 9.8, 1}, Case{0.05, 0.25, 9.8, 1},
                         Case{0.2, 0.5, 9.81, 0.7}, Case{0.1, 0.15, 9.81, 2.0}}) {
      const std::array<double, 5> pa = {c.slope, c.alpha, c.g, c.l, 1.0};
      const Vec p = Eigen::Map<const Vec>(pa.data(), 5);
      const double w_star = RimlessWheelFixedPoint(pa.data());
      for (const double w : {w_star, 1.5 * w_star, 0.9 * w_star + 1.0}) {
        ASSERT_TRUE(RimlessWheelRollsOver(w, pa.data()));
        const Vec y0 = Eigen::Vector2d(c.slope - c.alpha, w);
        const SimulationResult r = sim.Simulate(y0, Vec(0), p, 1);
        ASSERT_EQ(r.status, SimulationStatus::kCompleted) << r.message;
        ASSERT_EQ(r.events.size(), 1);
        // Independent closed form, written out here.
        const double expected = std::cos(2 * c.alpha) *
            std::sqrt(w * w + 4 * (c.g / c.l) * std::sin(c.alpha) * std::sin(c.slope));
        EXPECT_NEAR(r.y_final[RW::kDTheta], expected, 100 * rtol * expected)
            << "rtol " << rtol << " slope " << c.slope << " alpha " << c.alpha << " w " << w;
        EXPECT_EQ(r.y_final[RW::kTheta], c.slope - c.alpha);
        const double t_expected = RimlessStrideTime(w, pa);
        EXPECT_NEAR(r.events[0].time, t_expected, 100 * rtol * t_expected)
            << "rtol " << rtol << " slope " << c.slope << " alpha " << c.alpha << " w " << w;
      }
    }
  }
}

TEST_P(RimlessWheelSim, RollsToTheFixedPointAtTheClosedFormRate) {
  const RW m;
  Simulator sim(m, WithMethod(GetParam()));
  const Vec p = m.DefaultParameters();
  const double w_star = RimlessWheelFixedPoint(p.data());
  const double d0 = 0.3;
  const SimulationResult r = sim.Simulate(Eigen::Vector2d(p[RW::kSlope] - p[RW::kAlpha], w_star + d0),
                                          Vec(0), p, 8);
  ASSERT_EQ(r.status, SimulationStatus::kCompleted) << r.message;
  ASSERT_EQ(r.events.size(), 8);
  double w = w_star + d0;
  for (int k = 0; k < 8; ++k) {
    w = RimlessWheelReturnMap(w, p.data());
    EXPECT_NEAR(r.events.y_plus(k)[RW::kDTheta], w, 1e-8);
  }
  // The deviation shrinks by about the multiplier cos^2(2 alpha) = 0.5 per stride.
  const double ratio = (r.events.y_plus(7)[RW::kDTheta] - w_star) /
                       (r.events.y_plus(6)[RW::kDTheta] - w_star);
  EXPECT_NEAR(ratio, 0.5, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Integrators, RimlessWheelSim, ::testing::ValuesIn(kMethods), MethodName);

// ---------------------------------------------------------------------------------------------
// bouncing_ball: impact times over many bounces against the closed form, until chatter.

using B = BouncingBall;

class BouncingBallSim : public ::testing::TestWithParam<IntegratorMethod> {};

TEST_P(BouncingBallSim, ImpactTimesMatchTheClosedFormUntilChatter) {
  const B m;
  for (const double e : {0.5, 0.8}) {
    for (const double rtol : {1e-8, 1e-10}) {
      const SimulatorOptions o = WithMethod(GetParam(), rtol);
      Simulator sim(m, o);
      const Vec p = Eigen::Vector2d(9.81, e), y0 = m.DefaultContinuousState();
      const SimulationResult r = sim.Simulate(y0, Vec(0), p, 100000);
      EXPECT_EQ(r.status, SimulationStatus::kChatter) << "e " << e << ": " << r.message;
      ASSERT_GT(r.events.size(), 10);
      const double t_zeno = BouncingBallZenoTime(1.0, 0.0, p.data());
      double worst = 0;
      for (int k = 0; k < r.events.size(); ++k) {
        const double t_k = BouncingBallImpactTime(k, 1.0, 0.0, p.data());
        // An impact of speed u is located to about atol / u in time, on top of the relative error.
        const double u = std::sqrt(2 * 9.81) * std::pow(e, k);
        const double tol = 100 * rtol * t_k + 100 * o.atol / u;
        EXPECT_NEAR(r.events[k].time, t_k, tol) << "impact " << k << " e " << e << " rtol " << rtol;
        EXPECT_EQ(r.events.y_plus(k)[B::kH], 0.0);
        EXPECT_DOUBLE_EQ(r.events.y_plus(k)[B::kV], -e * r.events.y_minus(k)[B::kV]);
        worst = std::max(worst, std::abs(r.events[k].time - t_k));
      }
      EXPECT_LT(r.t_final, t_zeno);
      RecordProperty("worst_time_error_e" + std::to_string(e) + "_rtol" + std::to_string(rtol),
                     std::to_string(worst));
    }
  }
}

TEST_P(BouncingBallSim, ElasticBallBouncesForeverWithTheClosedFormPeriod) {
  const B m;
  Simulator sim(m, WithMethod(GetParam()));
  const Vec p = Eigen::Vector2d(9.81, 1.0), y0 = m.DefaultContinuousState();
  const SimulationResult r = sim.Simulate(y0, Vec(0), p, 50);
  ASSERT_EQ(r.status, SimulationStatus::kCompleted) << r.message;
  ASSERT_EQ(r.events.size(), 50);
  for (int k = 0; k < 50; ++k) {
    const double t_k = BouncingBallImpactTime(k, 1.0, 0.0, p.data());
    EXPECT_NEAR(r.events[k].time, t_k, 100 * sim.options().rtol * t_k) << "impact " << k;
    EXPECT_NEAR(-r.events.y_minus(k)[B::kV], std::sqrt(2 * 9.81), 1e-8);
  }
}

INSTANTIATE_TEST_SUITE_P(Integrators, BouncingBallSim, ::testing::ValuesIn(kMethods), MethodName);

}  // namespace
}  // namespace hybridgait
