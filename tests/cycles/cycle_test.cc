// Limit-cycle search: published and closed-form cycles, failure statuses, options.
#include "hybridgait/cycles/cycle.h"

#include <cmath>
#include <complex>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "builtin_models.h"
#include "hybridgait/core/errors.h"
#include "test_models.h"

namespace hybridgait {
namespace {

using cycles_test::Hopf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// Garcia, Chatterjee, Ruina, Coleman 1998 (models/simplest_walker/README.md), slope 0.009.
constexpr double kStableTheta = 0.20031090049483, kStableDTheta = -0.19983247291764;
constexpr double kShortTheta = 0.19393736960624, kShortDTheta = -0.20386692731962;

class SimplestWalkerCycle : public ::testing::Test {
 protected:
  SimplestWalkerCycle() : model_(BuiltinModels().Create("simplest_walker")) {
    p_ = model_->DefaultParameters();
    p_[model_->parameters().IndexOf("slope")] = 0.009;
  }
  Eigen::VectorXd Guess(double theta, double dtheta) const {
    Eigen::VectorXd y = model_->DefaultContinuousState();
    y[model_->continuous_states().IndexOf("theta")] = theta;
    y[model_->continuous_states().IndexOf("dtheta")] = dtheta;
    return y;
  }
  CycleResult Find(double theta, double dtheta, const CycleOptions& o = {}) const {
    return FindCycle(*model_, Guess(theta, dtheta), model_->DefaultDiscreteState(), p_, o);
  }
  std::unique_ptr<HybridModel> model_;
  Eigen::VectorXd p_;
};

TEST_F(SimplestWalkerCycle, FindsThePublishedStableGait) {
  CycleOptions o;
  o.floquet.method = FloquetMethod::kExact;
  const CycleResult c = Find(0.2, -0.2, o);
  ASSERT_TRUE(c.converged()) << c.message;
  EXPECT_NEAR(c.state[0], kStableTheta, 1e-9);
  EXPECT_NEAR(c.state[1], kStableDTheta, 1e-9);
  // The state is completed on the section.
  EXPECT_NEAR(c.state[2], 2 * c.state[0], 1e-15);
  EXPECT_NEAR(c.state[3], (1 - std::cos(2 * c.state[0])) * c.state[1], 1e-15);
  EXPECT_LE(c.residual, o.residual_tolerance);
  EXPECT_THAT(c.residual_names, ::testing::ElementsAre("theta", "dtheta"));
  EXPECT_THAT(c.unknown_names, ::testing::ElementsAre("theta", "dtheta"));
  // Newton-like convergence from a nearby guess: a few iterations, about a dozen strides.
  EXPECT_LE(c.iterations, 6);
  EXPECT_LE(c.strides_simulated, 20);
  ASSERT_EQ(c.events.size(), 1);
  EXPECT_DOUBLE_EQ(c.events[0].time, c.stride_time);
  EXPECT_GT(c.stride_time, 3.5);
  EXPECT_LT(c.stride_time, 4.5);
  ASSERT_TRUE(c.floquet_computed);
  ASSERT_TRUE(c.floquet.ok()) << c.floquet.message;
  EXPECT_TRUE(c.floquet.stable);
  ASSERT_EQ(c.floquet.multipliers.size(), 4u);
  int dependent = 0;
  for (const FloquetMultiplier& m : c.floquet.multipliers) {
    if (m.kind == MultiplierKind::kSectionDependent) {
      ++dependent;
      EXPECT_EQ(m.value, 0.0);
    }
  }
  EXPECT_EQ(dependent, 2);  // phi and dphi
  // The README's pair -0.1901 +/- 0.5576i (|mu| 0.590), to the accuracy of central differences
  // of the stride map (they agree with the exact monodromy to about 1e-8).
  const auto nt = c.floquet.NonTrivial();
  ASSERT_EQ(nt.size(), 2u);
  for (const auto& mu : nt) {
    EXPECT_NEAR(mu.real(), -0.19009984, 1e-6) << mu;
    EXPECT_NEAR(std::abs(mu.imag()), 0.55759878, 1e-6) << mu;
  }
  EXPECT_NEAR(nt[0].imag(), -nt[1].imag(), 1e-12);  // a conjugate pair
  EXPECT_NEAR(c.floquet.max_abs, std::abs(std::complex<double>(-0.19009984, 0.55759878)), 1e-6);
}

// On this gait the stance leg passes the slope normal (heelstrike is armed) before the mid-swing
// scuffing crossing: the simulator holds the guard, armed past, until it has returned.
TEST(SimplestWalkerShortGait, FindsTheUnstableShortPeriodGaitFromANearbyGuess) {
  const auto model_ptr = BuiltinModels().Create("simplest_walker");
  const HybridModel& model = *model_ptr;
  Eigen::VectorXd y = model.DefaultContinuousState();
  y[0] = 0.194;
  y[1] = -0.204;
  CycleOptions o;
  o.floquet.method = FloquetMethod::kExact;
  const CycleResult c = FindCycle(model, y, Eigen::VectorXd(), model.DefaultParameters(), o);
  ASSERT_TRUE(c.converged()) << c.message;
  EXPECT_NEAR(c.state[0], kShortTheta, 1e-9);
  EXPECT_NEAR(c.state[1], kShortDTheta, 1e-9);
  ASSERT_TRUE(c.floquet.ok()) << c.floquet.message;
  EXPECT_FALSE(c.floquet.stable);
  const auto nt = c.floquet.NonTrivial();
  ASSERT_EQ(nt.size(), 2u);
  EXPECT_NEAR(std::abs(nt[0]), 4.0, 0.5);  // one multiplier near 4 (Garcia et al. 1998)
  EXPECT_NEAR(std::abs(nt[0]), 4.003864374, 1e-6);  // the README's 4.004 (find-cycle example)
  EXPECT_NEAR(std::abs(nt[1]), 0.4595895939, 1e-6);
  EXPECT_DOUBLE_EQ(c.floquet.max_abs, std::abs(nt[0]));
  // From its neighbourhood, the stable gait.
  y[0] = 0.2;
  y[1] = -0.2;
  const CycleResult s = FindCycle(model, y, Eigen::VectorXd(), model.DefaultParameters(), o);
  ASSERT_TRUE(s.converged()) << s.message;
  EXPECT_NEAR(s.state[0], kStableTheta, 1e-9);
  EXPECT_NEAR(s.state[1], kStableDTheta, 1e-9);
  EXPECT_TRUE(s.floquet.stable);
}

TEST_F(SimplestWalkerCycle, DoglegAndExactJacobianFindTheSameGait) {
  CycleOptions dogleg;
  dogleg.trust_region = TrustRegionStrategy::kDogleg;
  dogleg.compute_floquet = false;
  CycleOptions exact;
  exact.jacobian = CycleJacobian::kExact;
  exact.compute_floquet = false;
  for (const CycleOptions& o : {dogleg, exact}) {
    const CycleResult c = Find(0.2, -0.2, o);
    ASSERT_TRUE(c.converged()) << c.message;
    EXPECT_NEAR(c.state[0], kStableTheta, 1e-9);
    EXPECT_NEAR(c.state[1], kStableDTheta, 1e-9);
    EXPECT_FALSE(c.floquet_computed);
  }
  // The exact Jacobian costs one stride (plus sensitivities) instead of 2 per unknown.
  const CycleResult fd = Find(0.2, -0.2, dogleg);
  const CycleResult ex = Find(0.2, -0.2, exact);
  EXPECT_LT(ex.strides_simulated, fd.strides_simulated);
}

TEST_F(SimplestWalkerCycle, AGuessFromWhichTheWalkerFallsIsAStatusWithAMessage) {
  // Leaning forward but rolling backwards: the stance leg never passes the normal.
  const CycleResult c = Find(0.2, 0.1);
  EXPECT_EQ(c.status, CycleStatus::kFellFromGuess);
  EXPECT_FALSE(c.converged());
  EXPECT_THAT(c.message, HasSubstr("initial guess failed"));
  EXPECT_THAT(c.message, HasSubstr("t_max"));
  EXPECT_FALSE(c.floquet_computed);
  EXPECT_EQ(c.strides_simulated, 1);
  EXPECT_STREQ(ToString(c.status), "fell_from_guess");
}

TEST_F(SimplestWalkerCycle, StopsAtMaxIterationsWithAStatus) {
  CycleOptions o;
  o.max_iterations = 1;
  o.residual_tolerance = 1e-14;  // out of reach of the integrator
  const CycleResult c = Find(0.2, -0.2, o);
  EXPECT_FALSE(c.converged());
  EXPECT_TRUE(c.status == CycleStatus::kMaxIterations) << ToString(c.status) << ": " << c.message;
  EXPECT_THAT(c.message, HasSubstr("within 1 iterations"));
  EXPECT_TRUE(std::isfinite(c.residual));
}

// The rimless wheel's fixed point and multiplier in closed form (Coleman 1998; Tedrake):
// omega* = cot(2 alpha) sqrt(4 (g/l) sin(alpha) sin(slope)), lambda = cos^2(2 alpha).
TEST(RimlessWheelCycle, ClosedFormFixedPointAndMultiplierOverSlopesAndAlphas) {
  const auto model = BuiltinModels().Create("rimless_wheel");
  const int slope = model->parameters().IndexOf("slope");
  const int alpha = model->parameters().IndexOf("alpha");
  const int dtheta = model->continuous_states().IndexOf("dtheta");
  const int theta = model->continuous_states().IndexOf("theta");
  const std::vector<std::pair<double, double>> cases = {
      {0.04, 0.2}, {0.04, 0.3}, {0.08, 0.25}, {0.08, M_PI / 8}, {0.15, 0.3}, {0.15, 0.45}};
  for (const auto& [s, a] : cases) {
    {
      Eigen::VectorXd p = model->DefaultParameters();
      p[slope] = s;
      p[alpha] = a;
      const double g = p[model->parameters().IndexOf("g")], l = p[model->parameters().IndexOf("l")];
      const double omega = std::sqrt(4 * (g / l) * std::sin(a) * std::sin(s)) / std::tan(2 * a);
      const double lambda = std::pow(std::cos(2 * a), 2);
      Eigen::VectorXd y = model->DefaultContinuousState();
      y[dtheta] = 1.3 * omega;
      for (FloquetMethod method : {FloquetMethod::kExact, FloquetMethod::kFiniteDifference}) {
        CycleOptions o;
        // A tight integrator so the fixed point itself is good to 1e-10.
        o.stride_map.simulator.rtol = 1e-12;
        o.stride_map.simulator.atol = 1e-14;
        o.residual_tolerance = 1e-11;
        o.floquet.method = method;
        const CycleResult c = FindCycle(*model, y, Eigen::VectorXd(), p, o);
        SCOPED_TRACE("slope " + std::to_string(s) + " alpha " + std::to_string(a) + " " +
                     ToString(method));
        ASSERT_TRUE(c.converged()) << c.message;
        EXPECT_NEAR(c.state[dtheta], omega, 1e-10 * omega);
        EXPECT_DOUBLE_EQ(c.state[theta], s - a);
        ASSERT_TRUE(c.floquet.ok()) << c.floquet.message;
        const auto nt = c.floquet.NonTrivial();
        ASSERT_EQ(nt.size(), 1u);
        EXPECT_NEAR(nt[0].imag(), 0.0, 1e-12);
        EXPECT_NEAR(nt[0].real(), lambda, method == FloquetMethod::kExact ? 1e-10 : 1e-6);
        EXPECT_TRUE(c.floquet.stable);
        // Speed from the model's stride length 2 l sin(alpha).
        ASSERT_TRUE(c.speed.has_value());
        EXPECT_NEAR(*c.speed * c.stride_time, 2 * l * std::sin(a), 1e-12);
      }
    }
  }
}

// A free parameter closed by a prescribed stride time: the Hopf oscillator's period is
// 2 pi / omega exactly, so the search must return omega = 2 pi / T.
TEST(FreeParameters, StrideTimeEquationFixesTheFrequency) {
  const Hopf model;
  CycleOptions o;
  o.stride_map.free_parameters = {"omega"};
  o.extra_equations = {{"stride_time", 5.0}};
  o.floquet.method = FloquetMethod::kExact;
  o.stride_map.simulator.rtol = 1e-12;  // a 1e-9 check on a stride of length 5
  o.stride_map.simulator.atol = 1e-14;
  const CycleResult c =
      FindCycle(model, Eigen::Vector2d(1.3, 0.0), Eigen::VectorXd(), model.DefaultParameters(), o);
  ASSERT_TRUE(c.converged()) << c.message;
  EXPECT_THAT(c.unknown_names, ::testing::ElementsAre("x", "omega"));
  EXPECT_THAT(c.residual_names, ::testing::ElementsAre("x", "stride_time"));
  const double omega = 2 * M_PI / 5.0;
  EXPECT_NEAR(c.parameters[1], omega, 1e-9);
  EXPECT_NEAR(c.unknowns[1], omega, 1e-9);
  EXPECT_NEAR(c.state[0], 1.0, 1e-9);
  EXPECT_NEAR(c.stride_time, 5.0, 1e-9);
  ASSERT_TRUE(c.floquet.ok()) << c.floquet.message;
  EXPECT_NEAR(c.floquet.max_abs, std::exp(-4 * M_PI * 0.1 / omega), 1e-9);
}

// The speed equation on the rimless wheel, with the slope free: the answer must lie on the
// closed-form family of cycles.
TEST(FreeParameters, SpeedEquationFindsTheSlopeOfAGivenSpeed) {
  const auto model = BuiltinModels().Create("rimless_wheel");
  for (CycleJacobian jac : {CycleJacobian::kCentralDifference, CycleJacobian::kExact}) {
    CycleOptions o;
    o.stride_map.free_parameters = {"slope"};
    o.extra_equations = {{"speed", 0.9}};
    o.jacobian = jac;
    o.compute_floquet = false;
    Eigen::VectorXd y = model->DefaultContinuousState();
    const CycleResult c =
        FindCycle(*model, y, Eigen::VectorXd(), model->DefaultParameters(), o);
    ASSERT_TRUE(c.converged()) << ToString(jac) << ": " << c.message;
    ASSERT_TRUE(c.speed.has_value());
    EXPECT_NEAR(*c.speed, 0.9, 1e-9);
    const double sl = c.parameters[0], a = c.parameters[1], g = c.parameters[2],
                 l = c.parameters[3];
    const double omega = std::sqrt(4 * (g / l) * std::sin(a) * std::sin(sl)) / std::tan(2 * a);
    EXPECT_NEAR(c.state[1], omega, 1e-8);
  }
}

// The rimless wheel's motion does not depend on its mass m: with m free (and a stride time to
// close the count of equations) the Jacobian has a zero column.
TEST(CycleStatuses, SingularJacobianIsReported) {
  const auto model = BuiltinModels().Create("rimless_wheel");
  CycleOptions o;
  o.stride_map.free_parameters = {"m"};
  o.extra_equations = {{"stride_time", 0.3}};
  const CycleResult c = FindCycle(*model, model->DefaultContinuousState(), Eigen::VectorXd(),
                                  model->DefaultParameters(), o);
  EXPECT_EQ(c.status, CycleStatus::kSingularJacobian) << ToString(c.status) << ": " << c.message;
  EXPECT_THAT(c.message, HasSubstr("singular"));
}

TEST(CycleOptionsTest, InvalidOptionsAndUnderdeterminedSystemsThrowWithTheFix) {
  const Hopf model;
  CycleOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.jacobian_relative_step = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("jacobian_relative_step = 0"));
  EXPECT_THAT([&] { CycleFinder f(model, o); },
              ThrowsMessage<InvalidArgument>(HasSubstr("jacobian_relative_step")));
  o = {};
  o.floquet.relative_step = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("floquet: relative_step"));
  o = {};
  o.stride_map.free_parameters = {"omega"};
  EXPECT_THAT([&] { CycleFinder f(model, o); },
              ThrowsMessage<InvalidArgument>(HasSubstr("add one extra equation")));
  o.extra_equations = {{"speed", 1.0}};
  EXPECT_THAT([&] { CycleFinder f(model, o); },
              ThrowsMessage<UnknownName>(HasSubstr("unknown stride output 'speed'")));
  o = {};
  o.stride_map.free_parameters = {"omgea"};
  EXPECT_THAT([&] { CycleFinder f(model, o); },
              ThrowsMessage<UnknownName>(HasSubstr("unknown parameter 'omgea'")));
  CycleFinder f(model);
  EXPECT_THROW(f.Find(Eigen::Vector3d(1, 0, 0), Eigen::VectorXd(), model.DefaultParameters()),
               InvalidArgument);
}

}  // namespace
}  // namespace hybridgait
