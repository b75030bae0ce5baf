// hybridgait::Optimize on the actuated biped (level ground, hip torque excitation): cost of
// transport lowered from the default gait by a derivative-free and by a gradient-based algorithm,
// the final gait re-checked by an independent cycle search; the optimum of this problem lies on
// a bound (smaller steps cost less), which both algorithms must find.
#include <gtest/gtest.h>

#include "actuated_biped/actuated_biped.h"
#include "hybridgait/optimize/optimize.h"
#include "recheck.h"

namespace hybridgait {
namespace {

using Vec = Eigen::VectorXd;

class ActuatedBipedOptimize : public ::testing::Test {
 protected:
  const ActuatedBiped m_;
  const Vec y_ = m_.DefaultContinuousState(), p_ = m_.DefaultParameters();
  OptimizeOptions Options(OptimizeAlgorithm a, int evals) const {
    OptimizeOptions o;
    o.objective = "COT";
    o.vary = {"hip_offset", "coship_1"};
    o.bounds = {{"hip_offset", 0.008, 0.016}, {"coship_1", -0.01, 0.016}};
    o.algorithm = a;
    o.max_evaluations = evals;
    o.cycle.jacobian = CycleJacobian::kExact;
    return o;
  }
  void Recheck(const OptimizeResult& r) const { RecheckOptimum(m_, y_, Vec(0), p_, r); }
};

TEST_F(ActuatedBipedOptimize, BothKindsOfAlgorithmLowerCostOfTransportToTheSameOptimum) {
  const OptimizeResult dfo = Optimize(m_, y_, Vec(0), p_, Options(OptimizeAlgorithm::kBobyqa, 40));
  const OptimizeResult grad = Optimize(m_, y_, Vec(0), p_, Options(OptimizeAlgorithm::kSlsqp, 40));
  for (const OptimizeResult* r : {&dfo, &grad}) {
    ASSERT_TRUE(r->ok()) << r->message;
    EXPECT_NEAR(r->start_objective, 0.0196533, 1e-6);  // the default gait
    EXPECT_LT(r->final_objective, r->start_objective - 5e-3);
    EXPECT_LE(r->periodicity_residual, 1e-9);
    EXPECT_NEAR(r->final_values[0], 0.008, 1e-6);  // hip_offset on its lower bound
    Recheck(*r);
  }
  EXPECT_NEAR(dfo.final_objective, grad.final_objective, 1e-6);
  EXPECT_NEAR(dfo.final_values[1], grad.final_values[1], 1e-3);
  EXPECT_LT(grad.evaluations, dfo.evaluations);  // gradients pay off
}

// Two runs with the same options give the same result bit for bit (no hidden state, no clock or
// random seed in the search). On this model a run takes a fraction of a second, so the check also
// runs in the sanitizer build.
TEST_F(ActuatedBipedOptimize, RunsAreDeterministic) {
  const OptimizeOptions o = Options(OptimizeAlgorithm::kCobyla, 8);
  const OptimizeResult a = Optimize(m_, y_, Vec(0), p_, o), b = Optimize(m_, y_, Vec(0), p_, o);
  ASSERT_TRUE(a.ok()) << a.message;
  ASSERT_EQ(a.final_values.size(), b.final_values.size());
  EXPECT_EQ(a.final_values, b.final_values);
  EXPECT_EQ(a.final_objective, b.final_objective);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_LT(a.final_objective, a.start_objective);  // it did move
}

}  // namespace
}  // namespace hybridgait
