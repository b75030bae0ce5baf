// bouncing_ball without the simulator: Newton's impact law, the closed-form impact times against
// the model's exact (polynomial) flow, energy, and the parameter checks.
#include "bouncing_ball/bouncing_ball.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "builtin_models.h"
#include "hybridgait/core/errors.h"

namespace hybridgait {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using B = BouncingBall;

TEST(BouncingBall, DefaultsAndImpactLaw) {
  const B m;
  EXPECT_EQ(m.DefaultContinuousState(), Eigen::Vector2d(1.0, 0.0));
  EXPECT_EQ(m.DefaultParameters(), Eigen::Vector2d(9.81, 0.8));
  EXPECT_EQ(m.events()[0].name, "impact");
  EXPECT_EQ(m.events()[0].direction, Direction::kFalling);
  const double p[2] = {9.81, 0.7};
  const double y_minus[2] = {1e-17, -3.0};
  double y_plus[2];
  EXPECT_TRUE(m.JumpMap(B::kImpact, 0.5, y_minus, nullptr, p, y_plus, nullptr));
  EXPECT_EQ(y_plus[B::kH], 0.0);
  EXPECT_DOUBLE_EQ(y_plus[B::kV], 2.1);
  // Energy per unit mass drops by e^2 at an impact on the floor.
  const double on_floor[2] = {0.0, -3.0};
  EXPECT_DOUBLE_EQ(*m.MechanicalEnergy(y_plus, nullptr, p),
                   0.49 * *m.MechanicalEnergy(on_floor, nullptr, p));
}

// Follows the model exactly: its flow is h'' = -g (checked here against FlowMap), so between
// impacts h(t) = h + v t - g t^2 / 2 and the next impact solves a quadratic.
TEST(BouncingBall, ClosedFormImpactTimesFollowTheModelsFlowAndJumpMap) {
  const B m;
  for (const auto& [h0, v0, e] : {std::tuple{1.0, 0.0, 0.8}, std::tuple{0.3, 2.0, 0.5},
                                  std::tuple{2.0, -1.0, 1.0}, std::tuple{0.0, 1.5, 0.9}}) {
    const double p[2] = {9.81, e};
    double y[2] = {h0, v0}, f[2];
    m.FlowMap(0, y, nullptr, p, f);
    ASSERT_EQ(f[0], v0);
    ASSERT_EQ(f[1], -9.81);
    double t = 0;
    for (int k = 0; k < 30; ++k) {
      const double g = p[0];
      const double dt = (y[1] + std::sqrt(y[1] * y[1] + 2 * g * y[0])) / g;
      t += dt;
      const double y_minus[2] = {0.0, y[1] - g * dt};
      m.JumpMap(B::kImpact, t, y_minus, nullptr, p, y, nullptr);
      EXPECT_NEAR(BouncingBallImpactTime(k, h0, v0, p), t, 1e-13 * t) << "impact " << k;
    }
    if (e < 1) {
      EXPECT_GT(BouncingBallZenoTime(h0, v0, p), BouncingBallImpactTime(20, h0, v0, p));
      EXPECT_NEAR(BouncingBallZenoTime(h0, v0, p), BouncingBallImpactTime(2000, h0, v0, p), 1e-12);
    } else {
      EXPECT_TRUE(std::isinf(BouncingBallZenoTime(h0, v0, p)));
    }
  }
}

TEST(BouncingBall, EnergyIsConservedByTheFlow) {
  const B m;
  const double p[2] = {9.81, 0.8};
  for (const Eigen::Vector2d& y : {Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(0.2, -4.0)}) {
    Eigen::Vector2d f;
    m.FlowMap(0, y.data(), nullptr, p, f.data());
    const double h = 1e-5;
    const Eigen::Vector2d yp = y + h * f, ym = y - h * f;
    EXPECT_NEAR((*m.MechanicalEnergy(yp.data(), nullptr, p) -
                 *m.MechanicalEnergy(ym.data(), nullptr, p)) / (2 * h),
                0.0, 1e-8);
  }
}

TEST(BouncingBall, RejectsParametersOutsideTheDomainWithTheRangeAndAFix) {
  const B m;
  for (double e : {0.0, 0.5, 1.0}) {
    const double p[2] = {9.81, e};
    EXPECT_NO_THROW(m.CheckParameters(p));
  }
  for (double e : {-0.1, 1.2}) {
    const double p[2] = {9.81, e};
    EXPECT_THAT([&] { m.CheckParameters(p); },
                ThrowsMessage<InvalidArgument>(AllOf(HasSubstr("parameter 'e'"),
                                                     HasSubstr("bouncing_ball"),
                                                     HasSubstr("[0, 1]"), HasSubstr("set e.g. e="))));
  }
  const double no_gravity[2] = {0.0, 0.8};
  EXPECT_THAT([&] { m.CheckParameters(no_gravity); },
              ThrowsMessage<InvalidArgument>(AllOf(HasSubstr("parameter 'g'"), HasSubstr("(0, inf)"))));
}

}  // namespace
}  // namespace hybridgait
