// passive_biped and compass_gait through hybridgait::Simulator: a passive-biped stride from the
// default state (touchdown located on its guard, post-impact state on alpha = -2 gamma, angular
// momentum about the new contact conserved through the impact, energy conserved along the flow),
// and the compass gait settling onto its period-one gait.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "compass_gait/compass_gait.h"
#include "hybridgait/sim/simulator.h"
#include "passive_biped/passive_biped.h"

namespace hybridgait {
namespace {

using Vec = Eigen::VectorXd;

TEST(PassiveBipedSim, StrideFromDefaultStateEndsAtTouchdown) {
  const PassiveBiped model;
  SimulatorOptions options;  // rtol 1e-10, atol 1e-12
  Simulator sim(model, options);
  const Vec y0 = model.DefaultContinuousState(), p = model.DefaultParameters();
  const SimulationResult r = sim.Simulate(y0, Vec(0), p, 1);
  ASSERT_EQ(r.status, SimulationStatus::kCompleted) << r.message;
  ASSERT_EQ(r.events.size(), 1);
  EXPECT_EQ(model.events()[r.events[0].event].name, "touchdown");
  const Vec ym = r.events.y_minus(0), yp = r.events.y_plus(0);
  using namespace passive_biped;
  // On the guard: swing-foot height zero with the swing leg in front.
  const double q[2] = {ym[kGamma], ym[kAlpha]};
  EXPECT_NEAR(model.stance().ContactHeight(q, p.data(), 1), 0.0, 1e-10);
  EXPECT_GT(ym[kAlpha], 0.0);
  EXPECT_GT(r.events[0].time, 0.5);
  // Post-impact state on the section alpha = -2 gamma (guard h_c = 0 gives gamma- + alpha- =
  // -gamma-, to the accuracy of the located root).
  EXPECT_NEAR(yp[kAlpha], -2 * yp[kGamma], 1e-9);
  // Energy conserved along the flow (rtol 1e-10): compare the start with the pre-impact state.
  const double e0 = *model.MechanicalEnergy(y0.data(), nullptr, p.data());
  EXPECT_NEAR(*model.MechanicalEnergy(ym.data(), nullptr, p.data()), e0, 1e-8);
  // Angular momentum about the new contact point through the impact.
  Touchdown<double> td;
  model.TouchdownImpact(ym.data(), p.data(), &td);
  const auto point = model.floating().ContactPosition(td.q_f.data(), p.data(), 0);
  EXPECT_NEAR(model.floating().AngularMomentum(td.q_f.data(), td.dq_f_plus.data(), p.data(), point),
              model.floating().AngularMomentum(td.q_f.data(), td.dq_f_minus.data(), p.data(), point),
              1e-14);
  EXPECT_EQ(td.y_plus, yp);
  // The stride length is the hip's advance: positive and less than a leg length.
  const double L = model.StrideLength(ym.data(), nullptr, p.data());
  EXPECT_GT(L, 0.1);
  EXPECT_LT(L, 1.0);
}

TEST(CompassGaitSim, SettlesOntoAPeriodicGait) {
  const CompassGait model;
  Simulator sim(model);
  const Vec y0 = model.DefaultContinuousState(), p = model.DefaultParameters();
  const int strides = 30;
  const SimulationResult r = sim.Simulate(y0, Vec(0), p, strides);
  ASSERT_EQ(r.status, SimulationStatus::kCompleted) << r.message;
  ASSERT_EQ(r.strides, strides);
  std::vector<Vec> post;
  for (int k = 0; k < r.events.size(); ++k) {
    ASSERT_TRUE(r.events[k].ends_stride);
    post.push_back(r.events.y_plus(k));
    // Heelstrike with the swing foot on the ground.
    const Vec ym = r.events.y_minus(k);
    EXPECT_NEAR(model.stance().ContactHeight(ym.data(), p.data(), 1), 0.0, 1e-9);
  }
  // Differences between successive post-impact states shrink geometrically: the ratio over the
  // last strides is the dominant Floquet multiplier magnitude, well below 1.
  std::vector<double> d;
  for (size_t k = 1; k < post.size(); ++k) d.push_back((post[k] - post[k - 1]).norm());
  const double rate = std::pow(d[d.size() - 1] / d[d.size() - 11], 1.0 / 10);
  EXPECT_LT(rate, 0.8);
  EXPECT_LT(d.back(), 1e-3 * d.front());
  for (size_t k = d.size() - 10; k < d.size(); ++k) EXPECT_LT(d[k], d[k - 1]);
  // The gait: symmetric heelstrike, legs forward-rotating.
  const Vec& y = post.back();
  EXPECT_NEAR(y[compass_gait::kThetaSw], -y[compass_gait::kThetaSt], 1e-9);
  EXPECT_LT(y[compass_gait::kThetaSt], 0.0);
  EXPECT_GT(y[compass_gait::kDThetaSt], 0.0);
}

}  // namespace
}  // namespace hybridgait
