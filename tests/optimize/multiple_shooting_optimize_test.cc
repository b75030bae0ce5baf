// Optimize with the inner cycle search by multiple shooting (CycleOptions::shooting in
// OptimizeOptions::cycle): on the actuated biped the optimum over a two-stride map cut into two
// segments is the optimum of single shooting over one stride (a period-one gait's cost of
// transport does not depend on the number of strides of the map), and periodicity as constraints
// refuses multiple shooting with the fix.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "actuated_biped/actuated_biped.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/optimize/optimize.h"
#include "recheck.h"

namespace hybridgait {
namespace multiple_shooting_optimize_test {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

OptimizeOptions Options(int strides, Shooting shooting) {
  OptimizeOptions o;
  o.objective = "COT";
  o.vary = {"hip_offset", "coship_1"};
  o.bounds = {{"hip_offset", 0.008, 0.016}, {"coship_1", -0.01, 0.016}};
  o.algorithm = OptimizeAlgorithm::kBobyqa;
  o.max_evaluations = 20;
  o.cycle.jacobian = CycleJacobian::kExact;
  o.cycle.compute_floquet = false;
  o.cycle.stride_map.strides = strides;
  o.cycle.shooting = shooting;
  return o;
}

TEST(MultipleShootingOptimize, TheOptimumIsSingleShootings) {
  const ActuatedBiped m;
  const Eigen::VectorXd y = m.DefaultContinuousState(), p = m.DefaultParameters();
  const OptimizeResult single = Optimize(m, y, Eigen::VectorXd(0), p, Options(1, Shooting::kSingle));
  const OptimizeResult multi = Optimize(m, y, Eigen::VectorXd(0), p, Options(2, Shooting::kMultiple));
  for (const OptimizeResult* r : {&single, &multi}) {
    ASSERT_TRUE(r->ok()) << r->message;
    EXPECT_LT(r->final_objective, r->start_objective - 5e-3);
    EXPECT_LE(r->periodicity_residual, 1e-9);
  }
  EXPECT_EQ(multi.cycle.segments, 2);
  EXPECT_NEAR(multi.start_objective, single.start_objective, 1e-10);
  EXPECT_NEAR(multi.final_objective, single.final_objective, 1e-8);
  ASSERT_EQ(multi.final_values.size(), 2);
  // hip_offset ends on its lower bound; COT is flat in coship_1 at the optimum, so the inner
  // searches' differences (1e-10) move BOBYQA's last iterate there by about 1e-6.
  EXPECT_NEAR(multi.final_values[0], single.final_values[0], 1e-9);
  EXPECT_NEAR(multi.final_values[1], single.final_values[1], 1e-5);
  // The final gait found again by single shooting over one stride (an independent search).
  RecheckOptimum(m, y, Eigen::VectorXd(0), p, multi);
}

TEST(MultipleShootingOptimize, PeriodicityConstraintsRefuseMultipleShootingWithTheFix) {
  const ActuatedBiped m;
  OptimizeOptions o = Options(2, Shooting::kMultiple);
  o.algorithm = OptimizeAlgorithm::kSlsqp;
  EXPECT_THAT([&] { Optimize(m, m.DefaultContinuousState(), Eigen::VectorXd(0),
                             m.DefaultParameters(), o); },
              ThrowsMessage<InvalidArgument>(HasSubstr("use periodicity inner")));
}

}  // namespace multiple_shooting_optimize_test
}  // namespace hybridgait
