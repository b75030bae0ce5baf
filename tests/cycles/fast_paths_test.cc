// The fast paths of the cycle search and the Floquet computation against the plain ones:
// - the Dormand-Prince variational integration of StrideSensitivity (used when the simulator's
//   method is dopri5) against the CVODES one, state and parameter columns;
// - a CycleFinder reused across searches (its stride map, Jacobian and Floquet calculator keep
//   their integrator memory) against a fresh one-shot FindCycle, bit for bit;
// - FloquetCalculator given the stride it would simulate, kept across calls, against
//   ComputeFloquet on a fresh map, bit for bit; a stride from another point is not reused.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "builtin_models.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/cycles/floquet.h"
#include "hybridgait/poincare/stride_derivatives.h"

namespace hybridgait {
namespace {

double MaxDiff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

SimulatorOptions Dopri5() {
  SimulatorOptions o;
  o.method = IntegratorMethod::kDopri5;
  return o;
}

CycleOptions BipedOptions(FloquetMethod floquet, CycleJacobian jacobian) {
  CycleOptions o;
  o.stride_map.simulator = Dopri5();
  o.floquet.method = floquet;
  o.jacobian = jacobian;
  return o;
}

Eigen::VectorXd BipedGuess(const HybridModel& m) {
  Eigen::VectorXd y = m.DefaultContinuousState();
  y.array() += 1e-3;
  return y;
}

// Both integrate the same variational equations at rtol 1e-12: they agree to about that, far
// below what separates either from finite differences (1e-8).
TEST(FastPaths, Dopri5SensitivitiesAgreeWithCvodes) {
  for (const char* name : {"simplest_walker", "passive_biped"}) {
    SCOPED_TRACE(name);
    const auto model = BuiltinModels().Create(name);
    StrideMapOptions mo;
    mo.simulator = Dopri5();
    StrideMap map(*model, mo);
    const Eigen::VectorXd p = model->DefaultParameters();
    const StrideResult stride =
        map.Apply(model->DefaultContinuousState(), model->DefaultDiscreteState(), p);
    ASSERT_TRUE(stride.ok()) << stride.message;
    SimulatorOptions fast = Dopri5(), plain;  // plain: CVODES (Adams)
    for (SimulatorOptions* o : {&fast, &plain}) {
      o->rtol = 1e-12;
      o->atol = 1e-14;
    }
    const std::vector<int> params = {0};  // the slope
    StrideSensitivity a(*model, fast, params), b(*model, plain, params);
    StrideDerivatives da, db;
    a.Compute(stride, &da);
    b.Compute(stride, &db);
    ASSERT_TRUE(da.ok) << da.message;
    ASSERT_TRUE(db.ok) << db.message;
    EXPECT_GT(da.sensitivity_steps, 0);
    const double scale = std::max(1.0, db.dyend_dystart.cwiseAbs().maxCoeff());
    std::printf("%s: dopri5 - CVODES: dyend/dy %.2e, dT/dy %.2e, dyend/dp %.2e (scale %.3g); "
                "steps %ld against %ld\n",
                name, MaxDiff(da.dyend_dystart, db.dyend_dystart),
                MaxDiff(da.dtime_dystart, db.dtime_dystart), MaxDiff(da.dyend_dp, db.dyend_dp),
                scale, da.sensitivity_steps, db.sensitivity_steps);
    EXPECT_LT(MaxDiff(da.dyend_dystart, db.dyend_dystart), 1e-10 * scale);
    EXPECT_LT(MaxDiff(da.dyminus_dystart, db.dyminus_dystart), 1e-10 * scale);
    EXPECT_LT(MaxDiff(da.dtime_dystart, db.dtime_dystart), 1e-10 * scale);
    EXPECT_LT(MaxDiff(da.dyend_dp, db.dyend_dp), 1e-9 * scale);
    EXPECT_LT(MaxDiff(da.dtime_dp, db.dtime_dp), 1e-9 * scale);
    // Kept memory: a second call gives the same numbers bit for bit.
    StrideDerivatives again;
    a.Compute(stride, &again);
    EXPECT_EQ(again.dyend_dystart, da.dyend_dystart);
    EXPECT_EQ(again.dyend_dp, da.dyend_dp);
  }
}

TEST(FastPaths, ReusedCycleFinderMatchesOneShotSearchBitForBit) {
  const auto model = BuiltinModels().Create("passive_biped");
  const Eigen::VectorXd y = BipedGuess(*model), z = model->DefaultDiscreteState(),
                        p = model->DefaultParameters();
  for (CycleJacobian jac : {CycleJacobian::kCentralDifference, CycleJacobian::kExact}) {
    for (FloquetMethod fm : {FloquetMethod::kFiniteDifference, FloquetMethod::kExact}) {
      SCOPED_TRACE(std::string(ToString(jac)) + " / " + ToString(fm));
      const CycleOptions o = BipedOptions(fm, jac);
      CycleFinder finder(*model, o);
      const CycleResult first = finder.Find(y, z, p);
      // Another search in between (from another guess) must not leave anything behind.
      const CycleResult other = finder.Find(model->DefaultContinuousState(), z, p);
      const CycleResult second = finder.Find(y, z, p);
      const CycleResult fresh = FindCycle(*model, y, z, p, o);
      ASSERT_TRUE(first.converged() && other.converged()) << first.message;
      ASSERT_TRUE(first.floquet.ok()) << first.floquet.message;
      for (const CycleResult* r : {&second, &fresh}) {
        EXPECT_EQ(r->state, first.state);
        EXPECT_EQ(r->iterations, first.iterations);
        EXPECT_EQ(r->floquet.monodromy, first.floquet.monodromy);
        EXPECT_EQ(r->floquet.stride_time_gradient, first.floquet.stride_time_gradient);
        EXPECT_EQ(r->floquet.max_abs, first.floquet.max_abs);
      }
      // The multipliers start from the search's own last stride.
      EXPECT_EQ(first.floquet.strides_simulated, fm == FloquetMethod::kExact ? 0 : 8);
      // The same as the plain computation on a fresh map from the cycle state: bit for bit, but
      // for the exact Jacobian with exact multipliers, whose derivatives come from the search's
      // one-pass integration of its last point ([y; S] in one error test, not the plain stride
      // and a second integration): equal to the level of the tolerances.
      StrideMap map(*model, o.stride_map);
      const FloquetResult plain = ComputeFloquet(map, first.state, z, first.parameters, o.floquet);
      ASSERT_TRUE(plain.ok()) << plain.message;
      if (jac == CycleJacobian::kExact && fm == FloquetMethod::kExact) {
        EXPECT_LT(MaxDiff(plain.monodromy, first.floquet.monodromy), 1e-7);
        EXPECT_NEAR(plain.max_abs, first.floquet.max_abs, 1e-7);
      } else {
        EXPECT_EQ(plain.monodromy, first.floquet.monodromy);
        EXPECT_EQ(plain.max_abs, first.floquet.max_abs);
      }
    }
  }
}

TEST(FastPaths, FloquetCalculatorReusesOnlyTheMatchingStride) {
  const auto model = BuiltinModels().Create("passive_biped");
  const Eigen::VectorXd z = model->DefaultDiscreteState(), p = model->DefaultParameters();
  const CycleResult c =
      FindCycle(*model, BipedGuess(*model), z, p,
                BipedOptions(FloquetMethod::kExact, CycleJacobian::kCentralDifference));
  ASSERT_TRUE(c.converged() && c.floquet.ok()) << c.message;
  StrideMapOptions mo;
  mo.simulator = Dopri5();
  StrideMap map(*model, mo);
  FloquetOptions exact;
  exact.method = FloquetMethod::kExact;
  const FloquetResult plain = ComputeFloquet(map, c.state, z, p, exact);
  ASSERT_TRUE(plain.ok()) << plain.message;

  FloquetCalculator calc(map);
  const StrideResult at_cycle = map.Apply(c.state, z, p);
  const StrideResult elsewhere = map.Apply(BipedGuess(*model), z, p);
  const FloquetResult given = calc.Compute(c.state, z, p, exact, &at_cycle);
  EXPECT_EQ(given.strides_simulated, 0);
  const FloquetResult wrong = calc.Compute(c.state, z, p, exact, &elsewhere);
  EXPECT_EQ(wrong.strides_simulated, 1);  // not that stride: simulated again
  const FloquetResult again = calc.Compute(c.state, z, p, exact);
  for (const FloquetResult* r : {&given, &wrong, &again}) {
    ASSERT_TRUE(r->ok()) << r->message;
    EXPECT_EQ(r->monodromy, plain.monodromy);
    EXPECT_EQ(r->stride_time_gradient, plain.stride_time_gradient);
  }
  // Other tolerances: the calculator makes new sensitivity memory for them.
  FloquetOptions looser = exact;
  looser.sensitivity_rtol = 1e-11;
  const FloquetResult l = calc.Compute(c.state, z, p, looser, &at_cycle);
  const FloquetResult lp = ComputeFloquet(map, c.state, z, p, looser);
  ASSERT_TRUE(l.ok() && lp.ok());
  EXPECT_EQ(l.monodromy, lp.monodromy);
  EXPECT_NE(l.monodromy, plain.monodromy);

  // Exact and finite-difference multipliers of the dopri5 map agree.
  FloquetOptions fd;
  const FloquetResult f = calc.Compute(c.state, z, p, fd, &at_cycle);
  ASSERT_TRUE(f.ok());
  std::printf("passive_biped dopri5 map: fd - exact monodromy %.2e, max |mu| %.2e\n",
              MaxDiff(f.monodromy, plain.monodromy), std::abs(f.max_abs - plain.max_abs));
  EXPECT_LT(MaxDiff(f.monodromy, plain.monodromy), 1e-6);
  EXPECT_NEAR(f.max_abs, plain.max_abs, 1e-8);
}

}  // namespace
}  // namespace hybridgait
