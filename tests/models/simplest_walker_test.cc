// simplest_walker without the simulator: the jump map and section formulas of Garcia et al. 1998,
// energy conservation by the flow, and the published fixed points reproduced by an independent
// RK4 integration of the model's own flow map.
#include "simplest_walker/simplest_walker.h"

#include <cmath>

#include <gtest/gtest.h>

#include "builtin_models.h"
#include "rk4_reference.h"

namespace hybridgait {
namespace {

using W = SimplestWalker;

Eigen::Vector4d OnSection(double theta, double dtheta) {
  return {theta, dtheta, 2 * theta, (1 - std::cos(2 * theta)) * dtheta};
}

TEST(SimplestWalker, IsRegisteredWithThePaperNames) {
  const auto m = BuiltinModels().Create("simplest_walker");
  EXPECT_EQ(m->continuous_states().Names(),
            (std::vector<std::string>{"theta", "dtheta", "phi", "dphi"}));
  EXPECT_EQ(m->parameters().Names(), std::vector<std::string>{"slope"});
  EXPECT_DOUBLE_EQ(m->DefaultParameters()[0], 0.009);
  ASSERT_EQ(m->ne(), 1);
  EXPECT_EQ(m->events()[0].name, "heelstrike");
  EXPECT_EQ(m->events()[0].direction, Direction::kRising);
  EXPECT_EQ(m->section().free, (std::vector<std::string>{"theta", "dtheta"}));
  EXPECT_EQ(m->section().periodic, (std::vector<std::string>{"theta", "dtheta"}));
  EXPECT_EQ(m->section().dependent, (std::vector<std::string>{"phi", "dphi"}));
}

TEST(SimplestWalker, DefaultStateIsThePublishedStableGaitOnTheSection) {
  const W m;
  const Eigen::VectorXd y = m.DefaultContinuousState();
  const Eigen::Vector4d expected = OnSection(0.20031090049483, -0.19983247291764);
  EXPECT_EQ(y[W::kTheta], expected[0]);
  EXPECT_EQ(y[W::kDTheta], expected[1]);
  EXPECT_DOUBLE_EQ(y[W::kPhi], expected[2]);
  EXPECT_DOUBLE_EQ(y[W::kDPhi], expected[3]);
  Eigen::Vector4d completed;
  m.CompleteSection(y.data(), nullptr, m.DefaultParameters().data(), completed.data());
  EXPECT_EQ(completed, Eigen::Vector4d(y));
}

TEST(SimplestWalker, JumpMapIsGarciaEq10) {
  const W m;
  const double slope = 0.009;
  const Eigen::Vector4d y_minus(-0.21, -0.23, -0.42, 0.05);
  Eigen::Vector4d y_plus;
  EXPECT_TRUE(m.JumpMap(W::kHeelstrike, 3.8, y_minus.data(), nullptr, &slope, y_plus.data(),
                        nullptr));
  const double c = std::cos(-0.42);
  EXPECT_DOUBLE_EQ(y_plus[0], 0.21);
  EXPECT_DOUBLE_EQ(y_plus[1], c * -0.23);
  EXPECT_DOUBLE_EQ(y_plus[2], 0.42);
  EXPECT_DOUBLE_EQ(y_plus[3], c * (1 - c) * -0.23);
  // It lands on the section: phi+ = 2 theta+, dphi+ = (1 - cos 2 theta+) dtheta+.
  EXPECT_DOUBLE_EQ(y_plus[2], 2 * y_plus[0]);
  EXPECT_NEAR(y_plus[3], (1 - std::cos(2 * y_plus[0])) * y_plus[1], 1e-16);
}

TEST(SimplestWalker, HeelstrikeIsArmedOnlyPastTheSlopeNormal) {
  const W m;
  const double slope = 0.009;
  const Eigen::Vector4d ahead = OnSection(0.2, -0.2), behind = OnSection(-0.2, -0.2);
  EXPECT_FALSE(m.EventActive(W::kHeelstrike, 0, ahead.data(), nullptr, &slope));
  EXPECT_TRUE(m.EventActive(W::kHeelstrike, 0, behind.data(), nullptr, &slope));
}

TEST(SimplestWalker, EnergyIsConservedByTheFlowAndStrideLengthIsTwoSinTheta) {
  const W m;
  const double slope = 0.009;
  for (const Eigen::Vector4d& y :
       {OnSection(0.2, -0.2), Eigen::Vector4d(-0.1, -0.3, 0.4, 1.2), Eigen::Vector4d(0.05, 0.1, -1, 2)}) {
    // dE/dt = grad E . f by a central difference along the flow direction.
    Eigen::Vector4d f, yp, ym;
    m.FlowMap(0, y.data(), nullptr, &slope, f.data());
    const double h = 1e-5;
    yp = y + h * f;
    ym = y - h * f;
    const double dedt = (*m.MechanicalEnergy(yp.data(), nullptr, &slope) -
                         *m.MechanicalEnergy(ym.data(), nullptr, &slope)) / (2 * h);
    EXPECT_NEAR(dedt, 0.0, 1e-10) << y.transpose();
  }
  const Eigen::Vector4d y_minus(-0.2, -0.2, -0.4, 0.1);
  EXPECT_DOUBLE_EQ(m.StrideLength(y_minus.data(), nullptr, &slope), 2 * std::sin(0.2));
}

// One stride by RK4 (step 1e-3, error ~1e-12) from a point on the section, through the model's
// heelstrike jump map.
struct Rk4Stride {
  testing::Rk4Crossing crossing;
  Eigen::Vector4d y_plus;
};
Rk4Stride StrideByRk4(const W& m, const Eigen::Vector4d& y0, double slope) {
  Rk4Stride s;
  s.crossing = testing::Rk4ToEvent(m, y0, nullptr, &slope, W::kHeelstrike, 1e-3, 10.0);
  if (s.crossing.found) {
    m.JumpMap(W::kHeelstrike, s.crossing.time, s.crossing.y_minus.data(), nullptr, &slope,
              s.y_plus.data(), nullptr);
  }
  return s;
}

TEST(SimplestWalker, IndependentRk4ReproducesThePublishedStableFixedPoint) {
  const W m;
  const Eigen::Vector4d y0 = OnSection(W::kStableTheta, W::kStableDTheta);
  const Rk4Stride s = StrideByRk4(m, y0, 0.009);
  ASSERT_TRUE(s.crossing.found);
  EXPECT_LT(s.crossing.y_minus[W::kTheta], 0);
  // Garcia's 14-digit fixed point returns to itself.
  EXPECT_NEAR(s.y_plus[W::kTheta], y0[W::kTheta], 1e-9);
  EXPECT_NEAR(s.y_plus[W::kDTheta], y0[W::kDTheta], 1e-9);
  EXPECT_NEAR(s.y_plus[W::kPhi], y0[W::kPhi], 2e-9);
  EXPECT_NEAR(s.y_plus[W::kDPhi], y0[W::kDPhi], 1e-9);
  // Energy is constant along the stance flow (RK4 keeps it to its own accuracy).
  EXPECT_LT(s.crossing.max_energy_drift, 1e-10);
  // Step length 2 sin|theta-| at heelstrike with theta- = -theta*.
  EXPECT_NEAR(m.StrideLength(s.crossing.y_minus.data(), nullptr, nullptr),
              2 * std::sin(W::kStableTheta), 1e-9);
}

TEST(SimplestWalker, IndependentRk4ReproducesThePublishedShortPeriodFixedPoint) {
  const W m;
  const Eigen::Vector4d y0 = OnSection(W::kUnstableTheta, W::kUnstableDTheta);
  const Rk4Stride s = StrideByRk4(m, y0, 0.009);
  ASSERT_TRUE(s.crossing.found);
  // Unstable, so the published digits' round-off grows over the stride: looser tolerance.
  EXPECT_NEAR(s.y_plus[W::kTheta], y0[W::kTheta], 1e-7);
  EXPECT_NEAR(s.y_plus[W::kDTheta], y0[W::kDTheta], 1e-7);
  // It is the faster gait of the two.
  const Rk4Stride stable = StrideByRk4(m, OnSection(W::kStableTheta, W::kStableDTheta), 0.009);
  EXPECT_LT(s.crossing.time, stable.crossing.time);
}

TEST(SimplestWalker, GuardSignPatternOverAStrideNeedsTheArmingRule) {
  // Along the stable gait the guard phi - 2 theta (1) rises from zero right after heelstrike with
  // theta > 0: a rising "crossing" at the restart that the arming rule theta < 0 excludes;
  // (2) falls through zero in mid-swing (foot scuffing): the wrong direction, never an event;
  // (3) rises through zero at the next heelstrike, with theta < 0. Classical RK4, step 1e-3.
  const W m;
  const double slope = 0.009;
  Eigen::Vector4d y = OnSection(W::kStableTheta, W::kStableDTheta), k1, k2, k3, k4;
  const double h = 1e-3;
  double g_prev = 0;
  int falling = 0, rising_armed = 0;
  bool rose_at_start = false;
  for (int k = 0; k < 5000 && rising_armed == 0; ++k) {
    m.FlowMap(0, y.data(), nullptr, &slope, k1.data());
    Eigen::Vector4d tmp = y + 0.5 * h * k1;
    m.FlowMap(0, tmp.data(), nullptr, &slope, k2.data());
    tmp = y + 0.5 * h * k2;
    m.FlowMap(0, tmp.data(), nullptr, &slope, k3.data());
    tmp = y + h * k3;
    m.FlowMap(0, tmp.data(), nullptr, &slope, k4.data());
    y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    double g;
    m.EventFunctions(0, y.data(), nullptr, &slope, &g);
    if (k == 0) {
      rose_at_start = g > 0 && !m.EventActive(W::kHeelstrike, 0, y.data(), nullptr, &slope);
    }
    if (g_prev > 0 && g <= 0) ++falling;
    if (g_prev < 0 && g >= 0 && m.EventActive(W::kHeelstrike, 0, y.data(), nullptr, &slope)) {
      ++rising_armed;
      EXPECT_LT(y[W::kTheta], 0);
    }
    g_prev = g;
  }
  EXPECT_TRUE(rose_at_start);
  EXPECT_EQ(falling, 1) << "one mid-swing scuffing crossing per stride";
  EXPECT_EQ(rising_armed, 1);
}

}  // namespace
}  // namespace hybridgait
