// hybridgait::Optimize on the actuated biped (level ground, hip torque excitation): cost of
// transport lowered from the default gait by a derivative-free and by a gradient-based algorithm,
// the final gait re-checked by an independent cycle search; the optimum of this problem lies on
// a bound (smaller steps cost less), which both algorithms must find. Honest outcomes (a run that
// does not lower the objective is `not_improved`, never `optimized`); the exact gradients of
// both periodicity formulations against central differences; MMA, CCSAQ, L-BFGS and BFGS with gradients
// along the cycles, and SLSQP in both formulations, at the optimum BOBYQA finds; several starts.
// Stability: the largest Floquet multiplier as the objective and as a bound, each final gait's
// multipliers found again by an independent cycle search with finite-difference Floquet
// multipliers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "actuated_biped/actuated_biped.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/optimize/optimize.h"
#include "recheck.h"

namespace hybridgait {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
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
  OptimizeResult Run(const OptimizeOptions& o) const { return Optimize(m_, y_, Vec(0), p_, o); }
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

// One evaluation leaves every algorithm at the start: a periodic gait whose objective did not
// fall is not an optimum.
TEST_F(ActuatedBipedOptimize, ARunThatDoesNotLowerTheObjectiveIsNotImproved) {
  for (OptimizeAlgorithm a : {OptimizeAlgorithm::kBobyqa, OptimizeAlgorithm::kSlsqp,
                              OptimizeAlgorithm::kMma, OptimizeAlgorithm::kBfgs}) {
    const OptimizeResult r = Run(Options(a, 1));
    EXPECT_EQ(r.status, OptimizeStatus::kNotImproved) << ToString(a) << ": " << r.message;
    EXPECT_FALSE(r.ok());
    EXPECT_LE(r.periodicity_residual, 1e-9);
    EXPECT_NEAR(r.final_objective, r.start_objective, 1e-8 * r.start_objective);
    EXPECT_THAT(r.message, HasSubstr("COT did not fall"));
  }
}

// The check differentiates what NLopt sees; a wrong derivative anywhere (state or parameter
// columns, the implicit solve, the scaling) shows as an error of order one.
TEST_F(ActuatedBipedOptimize, ExactGradientsAgreeWithCentralDifferences) {
  for (OptimizeAlgorithm a :
       {OptimizeAlgorithm::kSlsqp, OptimizeAlgorithm::kMma, OptimizeAlgorithm::kLbfgs}) {
    OptimizeOptions o = Options(a, 10);
    o.check_gradients = true;
    const OptimizeResult r = Run(o);
    ASSERT_EQ(r.status, OptimizeStatus::kGradientsChecked) << r.message;
    EXPECT_TRUE(r.ok());
    const GradientCheck& g = r.gradient_check;
    ASSERT_TRUE(g.computed);
    const bool inner = a != OptimizeAlgorithm::kSlsqp;
    EXPECT_LT(g.error, inner ? 1e-4 : 1e-3) << ToString(a) << ": d " << g.function << " / d "
                                            << g.variable << " exact " << g.exact << " central "
                                            << g.central;
    // inner: the objective over the 2 parameters; constraints: also every periodicity row, and
    // the free states' columns
    if (inner) {
      EXPECT_EQ(g.entries, 2);
    } else {
      EXPECT_GT(g.entries, 2 * 3);
    }
  }
}

TEST_F(ActuatedBipedOptimize, GradientMethodsReachTheDerivativeFreeOptimum) {
  const OptimizeResult dfo = Run(Options(OptimizeAlgorithm::kBobyqa, 40));
  ASSERT_TRUE(dfo.ok()) << dfo.message;
  OptimizeOptions slsqp_inner = Options(OptimizeAlgorithm::kSlsqp, 40);
  slsqp_inner.periodicity = PeriodicityFormulation::kInner;
  for (const OptimizeOptions& o :
       {Options(OptimizeAlgorithm::kMma, 40), Options(OptimizeAlgorithm::kCcsaq, 40),
        Options(OptimizeAlgorithm::kLbfgs, 40), Options(OptimizeAlgorithm::kSlsqp, 40),
        Options(OptimizeAlgorithm::kBfgs, 40), slsqp_inner}) {
    const OptimizeResult r = Run(o);
    ASSERT_TRUE(r.ok()) << ToString(o.algorithm) << ": " << r.message;
    EXPECT_NEAR(r.final_objective, dfo.final_objective, 1e-6) << ToString(o.algorithm);
    EXPECT_NEAR(r.final_values[0], 0.008, 1e-6) << ToString(o.algorithm);
    EXPECT_NEAR(r.final_values[1], dfo.final_values[1], 1e-3) << ToString(o.algorithm);
    EXPECT_LE(r.evaluations, dfo.evaluations) << ToString(o.algorithm);
    RecheckOptimum(m_, y_, Vec(0), p_, r);
  }
}

// Several starts: the given one and random ones within the bounds, each outcome kept, the best
// periodic gait the result, and the same numbers whatever the number of threads.
TEST_F(ActuatedBipedOptimize, SeveralStartsKeepTheBestAndDoNotDependOnTheThreadCount) {
  OptimizeOptions o = Options(OptimizeAlgorithm::kMma, 12);
  o.starts = 4;
  o.seed = 7;
  o.threads = 1;
  const OptimizeResult one = Run(o);
  o.threads = 3;
  const OptimizeResult three = Run(o);
  ASSERT_EQ(one.starts.size(), 4u);
  ASSERT_EQ(three.starts.size(), 4u);
  ASSERT_GE(one.best_start, 0) << one.message;
  for (size_t s = 0; s < 4; ++s) {
    EXPECT_EQ(one.starts[s].start_values, three.starts[s].start_values) << s;
    EXPECT_EQ(one.starts[s].final_values, three.starts[s].final_values) << s;
    EXPECT_EQ(one.starts[s].final_objective, three.starts[s].final_objective) << s;
    EXPECT_EQ(one.starts[s].evaluations, three.starts[s].evaluations) << s;
    if (one.starts[s].status == OptimizeStatus::kOptimized ||
        one.starts[s].status == OptimizeStatus::kNotImproved) {
      EXPECT_LE(one.final_objective, one.starts[s].final_objective) << s;  // the best is kept
    }
    for (Eigen::Index j = 0; j < 2; ++j) {  // random starts lie within the bounds
      EXPECT_GE(one.starts[s].start_values[j], o.bounds[static_cast<size_t>(j)].lower);
      EXPECT_LE(one.starts[s].start_values[j], o.bounds[static_cast<size_t>(j)].upper);
    }
  }
  EXPECT_NE(one.starts[1].start_values, one.starts[2].start_values);
  EXPECT_EQ(one.starts[0].start_values, one.start_values);  // the first is the given start
  EXPECT_EQ(one.final_values, three.final_values);
  EXPECT_EQ(one.best_start, three.best_start);
  int evaluations = 0;
  for (const StartOutcome& s : one.starts) evaluations += s.evaluations;
  EXPECT_EQ(one.evaluations, evaluations);
  o.starts = 0;
  EXPECT_THAT([&] { Run(o); }, ThrowsMessage<InvalidArgument>(HasSubstr("starts = 0")));
}

TEST_F(ActuatedBipedOptimize, InconsistentFormulationsAreRejectedWithTheFix) {
  OptimizeOptions o = Options(OptimizeAlgorithm::kMma, 3);
  o.periodicity = PeriodicityFormulation::kConstraints;
  EXPECT_THAT([&] { Run(o); }, ThrowsMessage<InvalidArgument>(HasSubstr("needs algorithm slsqp or auglag")));
  o = Options(OptimizeAlgorithm::kAuglag, 3);
  o.periodicity = PeriodicityFormulation::kInner;
  EXPECT_THAT([&] { Run(o); }, ThrowsMessage<InvalidArgument>(HasSubstr("auglag handles")));
  o = Options(OptimizeAlgorithm::kBobyqa, 3);
  o.check_gradients = true;
  EXPECT_THAT([&] { Run(o); }, ThrowsMessage<InvalidArgument>(HasSubstr("needs a gradient algorithm")));
  EXPECT_THAT([] { ParsePeriodicityFormulation("inside"); },
              ThrowsMessage<UnknownName>(HasSubstr("known: inner, constraints")));
}

// The largest multiplier modulus of the gait at r's final parameters, from a separate search
// with finite-difference multipliers.
double IndependentMaxAbs(const ActuatedBiped& m, const Vec& y, const Vec& p, const OptimizeResult& r) {
  Vec final_p = p;
  for (size_t i = 0; i < r.varied.size(); ++i) {
    final_p[m.parameters().IndexOf(r.varied[i])] = r.final_values[static_cast<Eigen::Index>(i)];
  }
  CycleOptions co;
  co.floquet.method = FloquetMethod::kFiniteDifference;
  const CycleResult c = FindCycle(m, y, Vec(0), final_p, co);
  EXPECT_TRUE(c.converged() && c.floquet.ok()) << c.message;
  return c.floquet.max_abs;
}

// Minimizing the largest modulus: from 0.7368 (the default gait) to 0.5987 at a corner of the
// bounds (the optimizer sees phi_64, 1.7% above it at the start).
TEST_F(ActuatedBipedOptimize, TheLargestMultiplierAsTheObjective) {
  OptimizeOptions o = Options(OptimizeAlgorithm::kBobyqa, 30);
  o.objective = kMaxAbsMultiplierObjective;
  const OptimizeResult r = Run(o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.start_objective, 0.736803, 1e-5);
  EXPECT_EQ(r.start_objective, r.start_max_abs_multiplier);
  EXPECT_GT(r.start_stability_measure, r.start_objective);
  EXPECT_LT(r.start_stability_measure, 1.02 * r.start_objective);
  EXPECT_LT(r.final_objective, 0.6);
  EXPECT_EQ(r.final_objective, r.final_max_abs_multiplier);
  EXPECT_GE(r.final_stability_measure, r.final_objective);
  EXPECT_LE(r.periodicity_residual, 1e-9);
  EXPECT_NEAR(IndependentMaxAbs(m_, y_, p_, r), r.final_objective, 1e-5);
}

// COT under max_multiplier 0.7: the start gait (0.737) is outside the bound, the final one inside
// (every multiplier, by the independent search too), and the stability costs COT: it ends above
// the unconstrained optimum 0.0108829 of the test above.
TEST_F(ActuatedBipedOptimize, TheLargestMultiplierBounded) {
  OptimizeOptions o = Options(OptimizeAlgorithm::kCobyla, 40);
  o.max_multiplier = 0.7;
  const OptimizeResult r = Run(o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GT(r.start_stability_measure, 0.7);
  EXPECT_LE(r.final_stability_measure, 0.7 * (1 + 1e-6));
  EXPECT_LE(r.final_max_abs_multiplier, r.final_stability_measure);
  EXPECT_LT(IndependentMaxAbs(m_, y_, p_, r), 0.7);
  EXPECT_GT(r.final_objective, 0.0108829 + 5e-3);
  Recheck(r);
}

// A bound below every gait within the bounds (the least phi_64 is 0.61): the final gait is
// periodic but outside it, a status of its own, never "optimized".
TEST_F(ActuatedBipedOptimize, AnUnreachableBoundIsBoundViolated) {
  OptimizeOptions o = Options(OptimizeAlgorithm::kCobyla, 10);
  o.max_multiplier = 0.3;
  const OptimizeResult r = Run(o);
  EXPECT_EQ(r.status, OptimizeStatus::kBoundViolated) << r.message;
  EXPECT_FALSE(r.ok());
  EXPECT_LE(r.periodicity_residual, 1e-9);
  EXPECT_THAT(r.message, HasSubstr("exceeds max_multiplier 0.3"));
}

TEST_F(ActuatedBipedOptimize, StabilityOptionsNeedDerivativeFreeAlgorithms) {
  OptimizeOptions o = Options(OptimizeAlgorithm::kBobyqa, 3);
  o.max_multiplier = 0.7;
  EXPECT_THAT([&] { Run(o); }, ThrowsMessage<InvalidArgument>(HasSubstr("needs algorithm cobyla")));
  o.algorithm = OptimizeAlgorithm::kCobyla;
  o.max_multiplier = -1;
  EXPECT_THAT([&] { Run(o); }, ThrowsMessage<InvalidArgument>(HasSubstr("max_multiplier")));
  o = Options(OptimizeAlgorithm::kSlsqp, 3);
  o.objective = kMaxAbsMultiplierObjective;
  EXPECT_THAT([&] { Run(o); }, ThrowsMessage<InvalidArgument>(HasSubstr("derivative-free")));
}

}  // namespace
}  // namespace hybridgait
