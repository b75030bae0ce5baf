// rimless_wheel without the simulator: the closed-form return map and fixed point (Tedrake,
// citing Coleman 1998) against the model's own energy and jump map, an independent RK4 stride, and
// the parameter checks.
#include "rimless_wheel/rimless_wheel.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "builtin_models.h"
#include "hybridgait/core/errors.h"
#include "rk4_reference.h"

namespace hybridgait {
namespace rimless_wheel_test {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using W = RimlessWheel;
constexpr double kPi = 3.14159265358979323846;

struct Params {
  double slope, alpha, g = 9.8, l = 1.0, m = 1.0;
  std::array<double, 5> p() const { return {slope, alpha, g, l, m}; }
};

// Written out here once more, independently of the library: cos(2a) sqrt(w^2 + 4 (g/l) sin a sin s).
double ReturnMap(double w, const Params& q) {
  return std::cos(2 * q.alpha) *
         std::sqrt(w * w + 4 * (q.g / q.l) * std::sin(q.alpha) * std::sin(q.slope));
}

TEST(RimlessWheel, DefaultStateIsTheClosedFormRollingFixedPoint) {
  const W m;
  const Eigen::VectorXd p = m.DefaultParameters();
  EXPECT_DOUBLE_EQ(p[W::kSlope], 0.08);
  EXPECT_DOUBLE_EQ(p[W::kAlpha], kPi / 8);
  EXPECT_DOUBLE_EQ(p[W::kG], 9.8);
  EXPECT_DOUBLE_EQ(p[W::kL], 1.0);
  EXPECT_DOUBLE_EQ(p[W::kM], 1.0);
  const Eigen::VectorXd y = m.DefaultContinuousState();
  EXPECT_DOUBLE_EQ(y[W::kTheta], 0.08 - kPi / 8);
  // cot(pi/4) = 1: omega* = sqrt(4 g sin(pi/8) sin(0.08)).
  EXPECT_NEAR(y[W::kDTheta], std::sqrt(4 * 9.8 * std::sin(kPi / 8) * std::sin(0.08)), 1e-14);
  EXPECT_NEAR(ReturnMap(y[W::kDTheta], {0.08, kPi / 8}), y[W::kDTheta], 1e-14);
  EXPECT_TRUE(RimlessWheelRollsOver(y[W::kDTheta], p.data()));
}

TEST(RimlessWheel, ClosedFormFixedPointAndMultiplierForSeveralWheels) {
  for (const Params& q : {Params{0.08, kPi / 8}, Params{0.05, 0.25}, Params{0.2, 0.5, 9.81, 0.7, 3},
                          Params{0.05, 0.1, 1.0, 1.0, 1.0}}) {
    const auto p = q.p();
    const double w = RimlessWheelFixedPoint(p.data());
    ASSERT_TRUE(std::isfinite(w));
    EXPECT_NEAR(ReturnMap(w, q), w, 1e-13 * w);
    EXPECT_NEAR(RimlessWheelReturnMap(w, p.data()), ReturnMap(w, q), 1e-15 * w);
    const double h = 1e-6 * w;
    const double slope_fd = (ReturnMap(w + h, q) - ReturnMap(w - h, q)) / (2 * h);
    EXPECT_NEAR(RimlessWheelMultiplier(p.data()), slope_fd, 1e-8);
    EXPECT_NEAR(RimlessWheelMultiplier(p.data()), std::pow(std::cos(2 * q.alpha), 2), 1e-15);
  }
  const auto eight_spokes = Params{0.08, kPi / 8}.p();
  EXPECT_NEAR(RimlessWheelMultiplier(eight_spokes.data()), 0.5, 1e-15);
  // No rolling gait uphill, or with spokes 90 degrees or more apart.
  EXPECT_TRUE(std::isnan(RimlessWheelFixedPoint(Params{-0.05, 0.3}.p().data())));
  EXPECT_TRUE(std::isnan(RimlessWheelFixedPoint(Params{0.05, 0.8}.p().data())));
  // A formal fixed point that cannot pass over the top of the spoke is no rolling gait:
  // cot(0.6) sqrt(4 g sin 0.3 sin 0.02) = 0.70 < sqrt(2 g (1 - cos 0.28)) = 0.87.
  EXPECT_TRUE(std::isnan(RimlessWheelFixedPoint(Params{0.02, 0.3}.p().data())));
}

TEST(RimlessWheel, ClosedFormReturnMapAgreesWithTheModelsEnergyAndJumpMap) {
  const W model;
  for (const Params& q : {Params{0.08, kPi / 8}, Params{0.15, 0.25, 9.81, 0.5, 2.0}}) {
    const auto p = q.p();
    for (double w : {1.0, 1.7, 3.0}) {
      // Energy conservation from theta+ = slope - alpha to the guard theta = slope + alpha, then
      // the model's plastic jump map.
      const double start[2] = {q.slope - q.alpha, w};
      const double e = *model.MechanicalEnergy(start, nullptr, p.data());
      const double at_guard = q.m * q.g * q.l * std::cos(q.slope + q.alpha);
      const double w_minus = std::sqrt(2 * (e - at_guard) / (q.m * q.l * q.l));
      const double y_minus[2] = {q.slope + q.alpha, w_minus};
      double y_plus[2];
      EXPECT_TRUE(model.JumpMap(W::kTouchdown, 0, y_minus, nullptr, p.data(), y_plus, nullptr));
      EXPECT_DOUBLE_EQ(y_plus[W::kTheta], q.slope - q.alpha);
      EXPECT_NEAR(y_plus[W::kDTheta], ReturnMap(w, q), 1e-13 * w);
    }
  }
}

TEST(RimlessWheel, IndependentRk4StrideReproducesTheReturnMap) {
  const W model;
  for (const Params& q : {Params{0.08, kPi / 8}, Params{0.04, 0.3}, Params{0.12, 0.2, 9.81, 0.8, 1}}) {
    const auto p = q.p();
    const double w = 1.3 * RimlessWheelFixedPoint(p.data());
    const Eigen::Vector2d y0(q.slope - q.alpha, w);
    const auto c = testing::Rk4ToEvent(model, y0, nullptr, p.data(), W::kTouchdown, 1e-3, 10.0);
    ASSERT_TRUE(c.found);
    EXPECT_NEAR(c.y_minus[W::kTheta], q.slope + q.alpha, 1e-12);
    double y_plus[2];
    model.JumpMap(W::kTouchdown, c.time, c.y_minus.data(), nullptr, p.data(), y_plus, nullptr);
    EXPECT_NEAR(y_plus[W::kDTheta], ReturnMap(w, q), 1e-10);
    EXPECT_LT(c.max_energy_drift, 1e-9);
  }
}

TEST(RimlessWheel, StrideLengthIsTheChordBetweenFeet) {
  const W model;
  const auto p = Params{0.1, 0.3, 9.8, 0.7, 1}.p();
  const double y[2] = {0.4, 1.0};
  EXPECT_DOUBLE_EQ(model.StrideLength(y, nullptr, p.data()), 2 * 0.7 * std::sin(0.3));
}

TEST(RimlessWheel, EnergyIsConservedByTheFlow) {
  const W model;
  const auto p = Params{0.1, 0.3, 9.81, 0.7, 2.5}.p();
  for (const Eigen::Vector2d& y : {Eigen::Vector2d(-0.2, 1.0), Eigen::Vector2d(0.3, -2.0)}) {
    Eigen::Vector2d f;
    model.FlowMap(0, y.data(), nullptr, p.data(), f.data());
    const double h = 1e-5;
    const Eigen::Vector2d yp = y + h * f, ym = y - h * f;
    EXPECT_NEAR((*model.MechanicalEnergy(yp.data(), nullptr, p.data()) -
                 *model.MechanicalEnergy(ym.data(), nullptr, p.data())) / (2 * h),
                0.0, 1e-8);
  }
}

TEST(RimlessWheel, RejectsParametersOutsideTheDomainWithTheRangeAndAFix) {
  const W model;
  auto with = [](int index, double value) {
    auto p = Params{0.08, kPi / 8}.p();
    p[static_cast<size_t>(index)] = value;
    return p;
  };
  EXPECT_NO_THROW(model.CheckParameters(with(W::kSlope, -0.1).data()));
  for (double alpha : {0.0, -0.2, kPi / 2, 2.0}) {
    EXPECT_THAT([&] { model.CheckParameters(with(W::kAlpha, alpha).data()); },
                ThrowsMessage<InvalidArgument>(AllOf(HasSubstr("parameter 'alpha'"),
                                                     HasSubstr("rimless_wheel"),
                                                     HasSubstr("(0, 1.570796327)"), HasSubstr("set e.g. alpha="))));
  }
  EXPECT_THAT([&] { model.CheckParameters(with(W::kL, 0.0).data()); },
              ThrowsMessage<InvalidArgument>(AllOf(HasSubstr("parameter 'l'"), HasSubstr("(0, inf)"))));
  EXPECT_THAT([&] { model.CheckParameters(with(W::kG, -9.8).data()); },
              ThrowsMessage<InvalidArgument>(AllOf(HasSubstr("parameter 'g'"), HasSubstr("-9.8"),
                                                   HasSubstr("(0, inf)"))));
  EXPECT_THAT([&] { model.CheckParameters(with(W::kM, 0.0).data()); },
              ThrowsMessage<InvalidArgument>(AllOf(HasSubstr("parameter 'm'"), HasSubstr("(0, inf)"))));
  EXPECT_THAT([&] { model.CheckParameters(with(W::kSlope, std::nan("")).data()); },
              ThrowsMessage<InvalidArgument>(HasSubstr("'slope'")));
}

}  // namespace rimless_wheel_test
}  // namespace hybridgait
