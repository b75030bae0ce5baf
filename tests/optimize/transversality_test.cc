// Event crossings' normalized rates (transversality.h) against closed forms on the bouncing
// ball, and the transversality constraint of optimize (min_event_rate) with its gradient along
// the cycles against central differences of independently found cycles on the actuated biped.
#include "hybridgait/optimize/transversality.h"

#include <cmath>

#include <gtest/gtest.h>

#include "actuated_biped/actuated_biped.h"
#include "bouncing_ball/bouncing_ball.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/optimize/optimize.h"

namespace hybridgait {
namespace transversality_test {

using Vec = Eigen::VectorXd;

// A ball thrown up at v0 from the floor lands at -v0: the guard h has gradient (1, 0) and the
// flow (v, -g), so rho = v0 / sqrt(v0^2 + g^2), with d rho / d v0 = g^2 / (v0^2 + g^2)^(3/2) and
// d rho / d g = -v0 g / (v0^2 + g^2)^(3/2).
TEST(EventCrossings, BouncingBallRateAndItsDerivativesMatchTheClosedForm) {
  const BouncingBall m;
  StrideMap map(m);
  Vec p = m.DefaultParameters();
  const double g = p[BouncingBall::kG];
  for (double v0 : {0.05, 1.0, 7.0}) {
    Vec y(2);
    y << 0.0, v0;
    const StrideResult s = map.Apply(y, Vec(0), p);
    ASSERT_TRUE(s.ok()) << s.message;
    const std::vector<EventCrossing> all = EventCrossings(m, s.simulation.events, p);
    ASSERT_EQ(all.size(), 1u);
    const double r2 = v0 * v0 + g * g;
    EXPECT_NEAR(all[0].rate, v0 / std::sqrt(r2), 1e-8) << v0;
    EXPECT_NEAR(all[0].time, 2 * v0 / g, 1e-8);
    const EventCrossing c = SmallestCrossing(m, s.simulation.events, p);
    EXPECT_EQ(c.index, all[0].index);
    Vec d_states, d_parameters;
    std::string why;
    ASSERT_TRUE(CrossingRateGradient(&map, y, Vec(0), p, c, {BouncingBall::kV},
                                     {BouncingBall::kG}, 1e-5, &d_states, &d_parameters, &why))
        << why;
    const double scale = std::pow(r2, 1.5);
    EXPECT_NEAR(d_states[0], g * g / scale, 1e-6 * g * g / scale + 1e-9) << v0;
    EXPECT_NEAR(d_parameters[0], -v0 * g / scale, 1e-6 * v0 * g / scale + 1e-9) << v0;
  }
}

// A crossing that the stride does not have is reported as lost, not differenced.
TEST(EventCrossings, MissingCrossingIsReported) {
  const BouncingBall m;
  StrideMap map(m);
  const Vec p = m.DefaultParameters();
  Vec y(2);
  y << 0.0, 1.0;
  double rate = 0;
  StrideResult work;
  EXPECT_TRUE(CrossingRate(&map, y, Vec(0), p, 0, 0, &work, &rate));
  EXPECT_FALSE(CrossingRate(&map, y, Vec(0), p, 0, 1, &work, &rate));  // one impact per stride
}

OptimizeOptions BipedOptions(OptimizeAlgorithm a) {
  OptimizeOptions o;
  o.objective = "COT";
  o.vary = {"hip_offset", "coship_1"};
  o.bounds = {{"hip_offset", 0.008, 0.016}, {"coship_1", -0.01, 0.016}};
  o.algorithm = a;
  o.max_evaluations = 40;
  o.cycle.jacobian = CycleJacobian::kExact;
  return o;
}

// The check compares the constraint's gradient along the cycles (strides' differences chained
// with the family's tangent) with central differences of the constraint at cycles found anew;
// a wrong chaining or scaling shows as an error of order one.
TEST(TransversalityConstraint, GradientAlongTheCyclesAgreesWithCentralDifferences) {
  const ActuatedBiped m;
  OptimizeOptions o = BipedOptions(OptimizeAlgorithm::kSlsqp);
  o.periodicity = PeriodicityFormulation::kInner;
  o.min_event_rate = 0.01;
  o.check_gradients = true;
  const OptimizeResult r =
      Optimize(m, m.DefaultContinuousState(), Vec(0), m.DefaultParameters(), o);
  ASSERT_EQ(r.status, OptimizeStatus::kGradientsChecked) << r.message;
  const GradientCheck& g = r.gradient_check;
  EXPECT_EQ(g.entries, 4);  // the objective's and the constraint's rows over 2 parameters
  EXPECT_LT(g.error, 1e-3) << "d " << g.function << " / d " << g.variable << " exact " << g.exact
                           << " central " << g.central;
  ASSERT_GE(r.start_crossing.index, 0);
  EXPECT_GT(r.start_crossing.rate, 0);
  EXPECT_LE(r.start_crossing.rate, 1);
}

// Without the bound the optimum (COT 0.010883, hip_offset on its lower bound) has a least rate
// of 0.2917 (the touchdown) and the start gait 0.3662: a bound of 0.33 between them is active at
// the constrained optimum, which costs more.
TEST(TransversalityConstraint, ActiveBoundIsKeptAtTheOptimum) {
  const ActuatedBiped m;
  OptimizeOptions o = BipedOptions(OptimizeAlgorithm::kSlsqp);
  o.periodicity = PeriodicityFormulation::kInner;
  o.min_event_rate = 0.33;
  const OptimizeResult r =
      Optimize(m, m.DefaultContinuousState(), Vec(0), m.DefaultParameters(), o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.start_crossing.rate, 0.3662, 1e-4);
  EXPECT_GE(r.final_crossing.rate, 0.33 * (1 - 1e-5));
  EXPECT_NEAR(r.final_crossing.rate, 0.33, 1e-4);
  EXPECT_GT(r.final_objective, 0.010883 + 1e-3);
  EXPECT_LT(r.final_objective, r.start_objective);
}

TEST(TransversalityConstraint, BadOptionsAreRefused) {
  OptimizeOptions o = BipedOptions(OptimizeAlgorithm::kBobyqa);
  o.min_event_rate = 0.01;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("min_event_rate needs"), std::string::npos) << why;
  o.algorithm = OptimizeAlgorithm::kSlsqp;  // constraints formulation by default
  EXPECT_FALSE(o.IsValid(&why));
  o.periodicity = PeriodicityFormulation::kInner;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.min_event_rate = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  o.min_event_rate = 1.5;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace transversality_test
}  // namespace hybridgait
