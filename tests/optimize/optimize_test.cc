// hybridgait::Optimize on the bounding quadruped: cost of transport lowered from the default
// excitation's gait, with a derivative-free algorithm (inner periodic solve) and gradient-based
// ones (periodicity as equality constraints; L-BFGS along the cycles); the final gait re-checked
// by an independent cycle search; determinism; bad options.
#include "hybridgait/optimize/optimize.h"
#include "recheck.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bounding_quadruped/bounding_quadruped.h"
#include "hybridgait/core/errors.h"

namespace hybridgait {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using Vec = Eigen::VectorXd;

class QuadrupedOptimize : public ::testing::Test {
 protected:
  const BoundingQuadruped m_;
  const Vec y_ = m_.DefaultContinuousState(), z_ = m_.DefaultDiscreteState(),
            p_ = m_.DefaultParameters();
  OptimizeOptions Options(OptimizeAlgorithm a, int evals) const {
    OptimizeOptions o;
    o.objective = "COT";
    o.vary = {"sinalphaF_1", "cosalphaF_1"};
    o.algorithm = a;
    o.max_evaluations = evals;
    o.cycle.jacobian = CycleJacobian::kExact;
    return o;
  }
  // The result's gait, found again from the default state at the final parameters by a separate
  // cycle search: periodic to 1e-9, with the reported objective.
  void Recheck(const OptimizeResult& r) const { RecheckOptimum(m_, y_, z_, p_, r); }
};

TEST_F(QuadrupedOptimize, DerivativeFreeLowersCostOfTransport) {
  const OptimizeResult r = Optimize(m_, y_, z_, p_, Options(OptimizeAlgorithm::kBobyqa, 8));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.start_objective, 0.18690805, 1e-7);  // the default excitation's gait
  EXPECT_LT(r.final_objective, r.start_objective - 5e-3);
  EXPECT_LE(r.periodicity_residual, 1e-9);
  EXPECT_TRUE(r.cycle.floquet_computed && r.cycle.floquet.ok());
  EXPECT_GT(r.nlopt_result, 0);
  EXPECT_EQ(r.nlopt_result_name, "MAXEVAL_REACHED");
  Recheck(r);
}

TEST_F(QuadrupedOptimize, GradientBasedWithPeriodicityConstraintsLowersCostOfTransport) {
  const OptimizeResult r = Optimize(m_, y_, z_, p_, Options(OptimizeAlgorithm::kSlsqp, 20));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(r.final_objective, r.start_objective - 1e-2);
  EXPECT_LE(r.periodicity_residual, 1e-9);
  Recheck(r);
}

// L-BFGS on the inner formulation: every search starts on the family's tangent from the last
// cycle, with its short budget; the gait it ends on is found again by an independent search.
TEST_F(QuadrupedOptimize, LbfgsAlongTheCyclesLowersCostOfTransport) {
  const OptimizeResult r = Optimize(m_, y_, z_, p_, Options(OptimizeAlgorithm::kLbfgs, 6));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(r.final_objective, r.start_objective - 5e-3);
  EXPECT_LE(r.periodicity_residual, 1e-9);
  EXPECT_TRUE(r.cycle.floquet_computed && r.cycle.floquet.ok());
  Recheck(r);
}

TEST_F(QuadrupedOptimize, NoGaitFromTheStartIsAStatus) {
  Vec y = y_;
  y[m_.continuous_states().IndexOf("y")] = 0.5;  // body far below the leg length: no gait near
  OptimizeOptions o = Options(OptimizeAlgorithm::kBobyqa, 3);
  o.cycle.max_iterations = 5;
  const OptimizeResult r = Optimize(m_, y, z_, p_, o);
  EXPECT_EQ(r.status, OptimizeStatus::kNoStartGait);
  EXPECT_THAT(r.message, HasSubstr("no limit cycle at the start"));
}

TEST_F(QuadrupedOptimize, BadOptionsThrowWithTheFix) {
  auto run = [&](OptimizeOptions o) { Optimize(m_, y_, z_, p_, o); };
  OptimizeOptions o = Options(OptimizeAlgorithm::kBobyqa, 3);
  o.objective = "COTT";
  EXPECT_THAT([&] { run(o); }, ThrowsMessage<UnknownName>(HasSubstr("unknown stride output 'COTT'")));
  o = Options(OptimizeAlgorithm::kBobyqa, 3);
  o.vary = {"sinalphaF_11"};
  EXPECT_THAT([&] { run(o); }, ThrowsMessage<UnknownName>(HasSubstr("sinalphaF_11")));
  o.vary = {};
  EXPECT_THAT([&] { run(o); }, ThrowsMessage<InvalidArgument>(HasSubstr("vary is empty")));
  o = Options(OptimizeAlgorithm::kBobyqa, 3);
  o.bounds = {{"sinalphaF_1", 0.3, 0.1}};
  EXPECT_THAT([&] { run(o); }, ThrowsMessage<InvalidArgument>(HasSubstr("inverted")));
  o.bounds = {{"sinalphaF_1", 0.0, std::nan("")}};
  EXPECT_THAT([&] { run(o); }, ThrowsMessage<InvalidArgument>(HasSubstr("not finite")));
  o.bounds = {{"sinalphaF_1", 0.2, 0.3}};  // the start 0.12 lies outside
  EXPECT_THAT([&] { run(o); }, ThrowsMessage<InvalidArgument>(HasSubstr("outside its bounds")));
  o.bounds = {{"kl", 1, 20}};
  EXPECT_THAT([&] { run(o); }, ThrowsMessage<InvalidArgument>(HasSubstr("not varied")));
  o = Options(OptimizeAlgorithm::kBobyqa, 3);
  o.vary = {"m3"};
  o.bounds = {{"m3", -1, 1}};  // m3 > 0 in the model's layout
  EXPECT_THAT([&] { run(o); }, ThrowsMessage<InvalidArgument>(HasSubstr("out of range")));
  EXPECT_THAT([] { ParseOptimizeAlgorithm("newton"); },
              ThrowsMessage<UnknownName>(HasSubstr("known: bobyqa, cobyla")));
}

}  // namespace
}  // namespace hybridgait
