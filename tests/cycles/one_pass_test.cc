// The one-pass exact derivatives (Dormand-Prince): the stride and its sensitivities from one
// integration of [y; S] (StrideSensitivity::SimulateWithDerivatives, StrideJacobian::
// ApplyAndCompute), against
// - the two-pass path (the plain stride, then every flow segment integrated again with its
//   sensitivities) on the same point: the same derivatives to the level of the tolerances;
// - central differences of the plain stride map (an independent reference);
// - the plain stride itself: the same end state, time, outputs and events;
// and the search that uses it: an exact-Jacobian cycle search integrates each point once, and
// finds the same cycle and multipliers as the plain paths.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../../lib/poincare/src/variational_model.h"
#include "../sim/test_models.h"
#include "alloc_counter.h"
#include "builtin_models.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/cycles/floquet.h"
#include "hybridgait/poincare/stride_derivatives.h"
#include "hybridgait/poincare/stride_jacobian.h"

namespace hybridgait {
namespace {

double MaxDiff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.size() ? (a - b).cwiseAbs().maxCoeff() : 0.0;
}
double Scale(const Eigen::MatrixXd& a) {
  return std::max(1.0, a.size() ? a.cwiseAbs().maxCoeff() : 0.0);
}

StrideMapOptions Dopri5Map() {
  StrideMapOptions o;
  o.simulator.method = IntegratorMethod::kDopri5;
  return o;
}

std::vector<int> AllStates(const HybridModel& m) {
  std::vector<int> s(static_cast<size_t>(m.ny()));
  for (int i = 0; i < m.ny(); ++i) s[static_cast<size_t>(i)] = i;
  return s;
}

// A start state a little off the model's default (a gait, or near one), so that nothing cancels
// by symmetry.
Eigen::VectorXd Start(const HybridModel& m) {
  Eigen::VectorXd y = m.DefaultContinuousState();
  y.array() += 1e-3;
  return y;
}

struct Case {
  const char* model;
  std::vector<std::string> params;  // parameter columns, by name
};

class OnePass : public ::testing::TestWithParam<Case> {};

TEST_P(OnePass, AgreesWithTwoPassAndCentralDifferencesAndThePlainStride) {
  const Case& c = GetParam();
  const auto model = BuiltinModels().Create(c.model);
  StrideMap map(*model, Dopri5Map());
  const Eigen::VectorXd y = Start(*model), z = model->DefaultDiscreteState(),
                        p = model->DefaultParameters();
  const std::vector<int> states = AllStates(*model);
  std::vector<int> params;
  for (const std::string& n : c.params) params.push_back(model->parameters().IndexOf(n, "test"));

  const StrideResult plain = map.Apply(y, z, p);
  ASSERT_TRUE(plain.ok()) << plain.message;
  StrideJacobian exact(map, /*exact=*/true), fd(map, /*exact=*/false);
  ASSERT_TRUE(exact.one_pass());
  StrideJacobianResult two, one, diff;
  exact.Compute(y, z, p, plain, states, params, &two);
  ASSERT_TRUE(two.ok) << two.message;
  const long plain_strides = map.strides_simulated();
  StrideResult stride;
  exact.ApplyAndCompute(y, z, p, states, params, &stride, &one);
  ASSERT_TRUE(one.ok) << one.message;
  // Integrated once, not through the map.
  EXPECT_EQ(map.strides_simulated(), plain_strides);
  EXPECT_EQ(exact.one_pass_strides(), 1);
  fd.Compute(y, z, p, plain, states, params, &diff);
  ASSERT_TRUE(diff.ok) << diff.message;

  // The stride: the plain map's to the level of the tolerances, with the same events, and the
  // model's own state in its log (not [y; S]).
  EXPECT_EQ(stride.y_start, plain.y_start);
  EXPECT_EQ(stride.z_end, plain.z_end);
  EXPECT_LT(MaxDiff(stride.y_end, plain.y_end), 1e-8 * Scale(plain.y_end));
  EXPECT_NEAR(stride.stride_time, plain.stride_time, 1e-8 * plain.stride_time);
  ASSERT_EQ(stride.outputs.size(), plain.outputs.size());
  EXPECT_LT(MaxDiff(stride.outputs, plain.outputs), 1e-8 * Scale(plain.outputs));
  const EventLog& a = stride.simulation.events;
  const EventLog& b = plain.simulation.events;
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.ny(), model->ny());
  EXPECT_EQ(stride.simulation.y_final.size(), model->ny());
  for (int k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].event, b[k].event);
    EXPECT_EQ(a[k].ends_stride, b[k].ends_stride);
    EXPECT_EQ(a[k].simultaneous, b[k].simultaneous);
    EXPECT_NEAR(a[k].time, b[k].time, 1e-8 * (1 + b[k].time));
    EXPECT_LT(MaxDiff(a.y_minus(k), b.y_minus(k)), 1e-8 * Scale(b.y_minus(k)));
  }

  // The derivatives: the two-pass ones to about the tolerances, central differences to theirs.
  const double s = Scale(two.dyend), so = Scale(two.doutputs);
  std::printf("%s: one - two pass dyend %.2e, doutputs %.2e; one - central differences dyend "
              "%.2e (scale %.3g)\n",
              c.model, MaxDiff(one.dyend, two.dyend), MaxDiff(one.doutputs, two.doutputs),
              MaxDiff(one.dyend, diff.dyend), s);
  EXPECT_EQ(one.dystart, two.dystart);
  EXPECT_LT(MaxDiff(one.dyend, two.dyend), 1e-6 * s);
  EXPECT_LT(MaxDiff(one.doutputs, two.doutputs), 1e-6 * so);
  EXPECT_LT(MaxDiff(one.dyend, diff.dyend), 1e-5 * s);
  EXPECT_LT(MaxDiff(one.doutputs, diff.doutputs), 1e-5 * so);

  // The full derivatives are kept for the stride they belong to, and only for it.
  const StrideDerivatives* d = exact.DerivativesOf(stride);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->dyend_dystart.rows(), model->ny());
  EXPECT_EQ(exact.DerivativesOf(plain) == nullptr, plain.y_start != stride.y_start);
  StrideResult elsewhere = stride;
  elsewhere.y_start[0] += 1e-3;
  EXPECT_EQ(exact.DerivativesOf(elsewhere), nullptr);
}

INSTANTIATE_TEST_SUITE_P(
    Models, OnePass,
    ::testing::Values(Case{"passive_biped", {}}, Case{"compass_gait", {}},
                    Case{"simplest_walker", {"slope"}}, Case{"passive_biped", {"slope"}},
                    Case{"actuated_biped", {"hip_offset"}}),
    [](const ::testing::TestParamInfo<Case>& param) {
      return std::string(param.param.model) + (param.param.params.empty() ? "" : "_params");
    });

// A two-stride map: the derivatives of both strides composed through the intermediate
// stride-ending event (a saltation there, the Poincare form at the end); outputs by central
// differences of the map, as on the two-pass path.
TEST(OnePassTwoStrides, AgreesWithTwoPass) {
  const auto model = BuiltinModels().Create("passive_biped");
  StrideMapOptions mo = Dopri5Map();
  mo.strides = 2;
  StrideMap map(*model, mo);
  const Eigen::VectorXd y = Start(*model), z = model->DefaultDiscreteState(),
                        p = model->DefaultParameters();
  const std::vector<int> states = AllStates(*model), params = {0};
  const StrideResult plain = map.Apply(y, z, p);
  ASSERT_TRUE(plain.ok()) << plain.message;
  StrideJacobian exact(map, /*exact=*/true);
  StrideJacobianResult two, one;
  exact.Compute(y, z, p, plain, states, params, &two);
  ASSERT_TRUE(two.ok) << two.message;
  StrideResult stride;
  exact.ApplyAndCompute(y, z, p, states, params, &stride, &one);
  ASSERT_TRUE(one.ok) << one.message;
  EXPECT_EQ(exact.one_pass_strides(), 2);
  EXPECT_EQ(stride.simulation.strides, 2);
  ASSERT_EQ(stride.simulation.events.size(), plain.simulation.events.size());
  EXPECT_LT(MaxDiff(stride.y_end, plain.y_end), 1e-8 * Scale(plain.y_end));
  EXPECT_LT(MaxDiff(stride.outputs, plain.outputs), 1e-8 * Scale(plain.outputs));
  EXPECT_LT(MaxDiff(one.dyend, two.dyend), 1e-6 * Scale(two.dyend));
  // The outputs' columns are central differences of the map around the same point (the same
  // plain strides): equal up to the differences' own noise.
  EXPECT_LT(MaxDiff(one.doutputs, two.doutputs), 1e-6 * Scale(two.doutputs));
}

// Two clocks reset at the same time: one group of simultaneous events, composed in the order
// applied, through both paths.
TEST(OnePassSimultaneous, AgreesWithTwoPass) {
  const testing::Clocks model(/*priority0=*/0, /*priority1=*/1);  // tick2 first: tick1 ends it
  SimulatorOptions o;
  o.method = IntegratorMethod::kDopri5;
  StrideMapOptions mo;
  mo.simulator = o;
  StrideMap map(model, mo);
  const Eigen::VectorXd z = model.DefaultDiscreteState(), p = model.DefaultParameters();
  // Two strides: tick2 alone once (x2 = 0.6 runs out first), then both at once.
  for (const Eigen::Vector2d& y : {Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(1.2, 0.6)}) {
    const StrideResult plain = map.Apply(y, z, p);
    ASSERT_TRUE(plain.ok()) << plain.message;
    StrideSensitivity sens(model, o, {0, 1});
    StrideDerivatives two, one;
    sens.Compute(plain, &two);
    ASSERT_TRUE(two.ok) << two.message;
    SimulationResult sim;
    sens.SimulateWithDerivatives(plain.y_start, z, p, 1, &sim, &one);
    ASSERT_TRUE(one.ok) << one.message;
    ASSERT_EQ(sim.events.size(), plain.simulation.events.size());
    bool simultaneous = false;
    for (int k = 0; k < sim.events.size(); ++k) simultaneous |= sim.events[k].simultaneous;
    EXPECT_EQ(simultaneous, y[0] == y[1]);
    EXPECT_EQ(sim.z_final, plain.simulation.z_final);  // the same order of application
    EXPECT_LT(MaxDiff(one.dyend_dystart, two.dyend_dystart), 1e-9);
    EXPECT_LT(MaxDiff(one.dtime_dystart, two.dtime_dystart), 1e-9);
    EXPECT_LT(MaxDiff(one.dyminus_dystart, two.dyminus_dystart), 1e-9);
    EXPECT_LT(MaxDiff(one.dyend_dp, two.dyend_dp), 1e-9);
    EXPECT_LT(MaxDiff(one.dtime_dp, two.dtime_dp), 1e-9);
    // Closed form: the stride ends when x1 runs out, T = x1, and x1 is reset to period1. At the
    // simultaneous reset the end time follows the first event of the group, tick2 (T = x2).
    const bool both = y[0] == y[1];
    EXPECT_NEAR(one.dtime_dystart[0], both ? 0.0 : 1.0, 1e-9);
    EXPECT_NEAR(one.dtime_dystart[1], both ? 1.0 : 0.0, 1e-9);
    EXPECT_NEAR(one.dyend_dp(0, 0), 1.0, 1e-9);
  }
}

// A search integrates thousands of strides: after the first, the one-pass stride and its
// derivatives (StrideSensitivity::SimulateWithDerivatives: the variational simulation, its
// projection and the composition) allocate nothing, parameter columns included.
TEST(OnePassSensitivity, AllocatesNothingAfterTheFirst) {
  if (!testing::AllocationCounter::Available()) GTEST_SKIP() << "sanitizer build";
  const auto model = BuiltinModels().Create("passive_biped");
  SimulatorOptions o;
  o.method = IntegratorMethod::kDopri5;
  const Eigen::VectorXd y = model->DefaultContinuousState(), z = model->DefaultDiscreteState(),
                        p = model->DefaultParameters();
  for (const std::vector<int>& params : {std::vector<int>{}, std::vector<int>{0}}) {
    StrideSensitivity sens(*model, o, params);
    SimulationResult sim;
    StrideDerivatives d;
    sens.SimulateWithDerivatives(y, z, p, 1, &sim, &d);
    ASSERT_TRUE(d.ok) << d.message;
    const Eigen::MatrixXd first = d.dyend_dystart;
    testing::AllocationCounter counter;
    for (int i = 0; i < 5; ++i) sens.SimulateWithDerivatives(y, z, p, 1, &sim, &d);
    EXPECT_EQ(counter.count(), 0) << params.size() << " parameter columns";
    ASSERT_TRUE(d.ok);
    EXPECT_EQ(d.dyend_dystart, first);
  }
}

// The wrapper model itself: u = [y; vec(S)], the inner model's events read from y, every jump
// resets S to [I, 0], guard gradients padded with zeros, and what the Dormand-Prince simulator
// never calls throws a clear error instead of doing something undefined.
TEST(VariationalModel, WrapsTheModelsEventsAndResetsSAtJumps) {
  const auto model = BuiltinModels().Create("simplest_walker");
  const cycles_internal::VariationalModel v(*model, {0});
  const int ny = model->ny(), nu = ny * (1 + ny + 1);
  ASSERT_EQ(v.ny(), nu);
  EXPECT_EQ(v.ne(), model->ne());
  EXPECT_EQ(v.name(), model->name());
  const Eigen::VectorXd z = model->DefaultDiscreteState(), p = model->DefaultParameters();
  Eigen::VectorXd u = Eigen::VectorXd::Constant(nu, 0.5), up(nu), du(nu), dg(nu);
  u.head(ny) = model->DefaultContinuousState();
  Eigen::VectorXd gu(model->ne()), gy(model->ne()), yp(ny), zp(z.size()), zq(z.size()),
      dgy(ny);
  v.EventFunctions(0.1, u.data(), z.data(), p.data(), gu.data());
  model->EventFunctions(0.1, u.data(), z.data(), p.data(), gy.data());
  EXPECT_EQ(gu, gy);
  for (int e = 0; e < model->ne(); ++e) {
    EXPECT_EQ(v.EventActive(e, 0.1, u.data(), z.data(), p.data()),
              model->EventActive(e, 0.1, u.data(), z.data(), p.data()));
    double g1 = 0, g2 = 0;
    v.EventGradient(e, 0.1, u.data(), z.data(), p.data(), &g1, dg.data());
    model->EventGradient(e, 0.1, u.data(), z.data(), p.data(), &g2, dgy.data());
    EXPECT_EQ(g1, g2);
    EXPECT_EQ(dg.head(ny), dgy);
    EXPECT_TRUE(dg.tail(nu - ny).isZero());
    const bool ends = v.JumpMap(e, 0.1, u.data(), z.data(), p.data(), up.data(), zp.data());
    EXPECT_EQ(ends, model->JumpMap(e, 0.1, u.data(), z.data(), p.data(), yp.data(), zq.data()));
    EXPECT_EQ(up.head(ny), yp);
    Eigen::MatrixXd s0 = Eigen::MatrixXd::Zero(ny, ny + 1);
    s0.leftCols(ny).setIdentity();
    EXPECT_EQ(Eigen::Map<const Eigen::MatrixXd>(up.data() + ny, ny, ny + 1), s0);
  }
  // The flow: f, then (df/dy) S + [0, df/dp].
  Eigen::VectorXd f(ny);
  Eigen::MatrixXd jac(ny, ny);
  v.FlowMap(0.1, u.data(), z.data(), p.data(), du.data());
  model->FlowJacobian(0.1, u.data(), z.data(), p.data(), f.data(), jac.data());
  EXPECT_EQ(du.head(ny), f);
  const Eigen::Map<const Eigen::MatrixXd> S(u.data() + ny, ny, ny + 1), dS(du.data() + ny, ny,
                                                                             ny + 1);
  EXPECT_LT((dS.leftCols(ny) - jac * S.leftCols(ny)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_THROW(v.FlowJacobian(0.1, u.data(), z.data(), p.data(), du.data(), nullptr), Error);
  EXPECT_THROW(v.CompleteSection(u.data(), z.data(), p.data(), up.data()), Error);
  try {
    v.JumpJacobian(0, 0.1, u.data(), z.data(), p.data(), up.data(), zp.data(), nullptr);
    ADD_FAILURE() << "JumpJacobian did not throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not available"), std::string::npos) << e.what();
  }
}

TEST(OnePassSensitivity, NeedsDormandPrince) {
  const auto model = BuiltinModels().Create("simplest_walker");
  StrideSensitivity cvode(*model, SimulatorOptions{});
  EXPECT_FALSE(cvode.one_pass());
  SimulationResult sim;
  StrideDerivatives d;
  EXPECT_THROW(cvode.SimulateWithDerivatives(model->DefaultContinuousState(),
                                             model->DefaultDiscreteState(),
                                             model->DefaultParameters(), 1, &sim, &d),
               InvalidArgument);
  // The two-pass path with CVODE: ApplyAndCompute applies the map, then computes.
  StrideMap map(*model);
  StrideJacobian j(map, /*exact=*/true);
  EXPECT_FALSE(j.one_pass());
  StrideResult stride;
  StrideJacobianResult out;
  j.ApplyAndCompute(model->DefaultContinuousState(), model->DefaultDiscreteState(),
                    model->DefaultParameters(), {0, 1}, {}, &stride, &out);
  EXPECT_TRUE(out.ok) << out.message;
  EXPECT_EQ(map.strides_simulated(), 1);
  EXPECT_EQ(j.one_pass_strides(), 0);
}

TEST(OnePassSensitivity, AFailedStrideIsAStatusWithItsReason) {
  const auto model = BuiltinModels().Create("simplest_walker");
  StrideMap map(*model, Dopri5Map());
  StrideJacobian j(map, /*exact=*/true);
  Eigen::VectorXd y = model->DefaultContinuousState();
  y[0] = 0.2;
  y[1] = 0.1;  // leaning forward but rolling backwards: no heelstrike
  StrideResult stride;
  StrideJacobianResult out;
  j.ApplyAndCompute(y, model->DefaultDiscreteState(), model->DefaultParameters(), {0, 1}, {},
                    &stride, &out);
  EXPECT_FALSE(stride.ok());
  EXPECT_FALSE(out.ok);
  EXPECT_NE(out.message.find(stride.message), std::string::npos) << out.message;
  EXPECT_EQ(j.DerivativesOf(stride), nullptr);
}

// The exact-Jacobian search integrates its points once (but for its first candidate) and finds
// the cycle and multipliers of the central-difference search and of the plain exact Floquet.
TEST(OnePassSearch, IntegratesEachPointOnceAndFindsTheSameCycle) {
  const auto model = BuiltinModels().Create("passive_biped");
  const Eigen::VectorXd y = Start(*model), z = model->DefaultDiscreteState(),
                        p = model->DefaultParameters();
  CycleOptions o;
  o.stride_map = Dopri5Map();
  o.floquet.method = FloquetMethod::kExact;
  // The multipliers at the map's tolerances, those of the search's sensitivities.
  o.floquet.sensitivity_rtol = 0;
  o.floquet.sensitivity_atol = 0;
  CycleOptions fd = o;
  o.jacobian = CycleJacobian::kExact;
  const CycleResult one = FindCycle(*model, y, z, p, o);
  const CycleResult ref = FindCycle(*model, y, z, p, fd);
  ASSERT_TRUE(one.converged()) << one.message;
  ASSERT_TRUE(ref.converged()) << ref.message;
  std::printf("passive_biped exact search: %ld strides, %ld one-pass evaluations, %ld unused; "
              "central differences: %ld strides\n",
              one.strides_simulated, one.one_pass_evaluations, one.one_pass_unused,
              ref.strides_simulated);
  // Every step of this search is accepted. Each point is integrated once with its sensitivities,
  // but for the first candidate, which is evaluated plainly (the first step from a guess is the
  // likeliest to be rejected) and, accepted, gets the two-pass Jacobian: one plain stride in all.
  // The one one-pass evaluation without a Jacobian is the final point (converged, so the search
  // takes no step from it), whose derivatives give the multipliers (no stride, no integration).
  EXPECT_EQ(one.strides_simulated, one.one_pass_evaluations + 1);
  EXPECT_EQ(one.one_pass_unused, 1);
  EXPECT_EQ(ref.one_pass_evaluations, 0);
  ASSERT_TRUE(one.floquet.ok()) << one.floquet.message;
  EXPECT_EQ(one.floquet.strides_simulated, 0);
  EXPECT_EQ(one.floquet.sensitivity_steps, 0);
  EXPECT_GT(ref.floquet.sensitivity_steps, 0);  // the central-difference search has none to give
  EXPECT_LT(MaxDiff(one.state, ref.state), 1e-8);
  // Against the plain exact multipliers (plain stride, two-pass sensitivities) at the cycle.
  StrideMap map(*model, o.stride_map);
  const FloquetResult plain = ComputeFloquet(map, one.state, z, one.parameters, o.floquet);
  ASSERT_TRUE(plain.ok()) << plain.message;
  EXPECT_LT(MaxDiff(one.floquet.monodromy, plain.monodromy), 1e-7);
  EXPECT_NEAR(one.floquet.max_abs, plain.max_abs, 1e-7);
  EXPECT_NEAR(one.floquet.max_abs, ref.floquet.max_abs, 1e-7);
  // Other tolerances for the multipliers (the default, 1e-12): integrated on their own, from the
  // search's last stride.
  CycleOptions other = o;
  other.floquet = FloquetOptions();
  other.floquet.method = FloquetMethod::kExact;
  const CycleResult own = FindCycle(*model, y, z, p, other);
  ASSERT_TRUE(own.floquet.ok()) << own.floquet.message;
  EXPECT_EQ(own.floquet.strides_simulated, 0);
  EXPECT_GT(own.floquet.sensitivity_steps, 0);
  EXPECT_NEAR(own.floquet.max_abs, plain.max_abs, 1e-7);
}

// Searches whose trust region rejects candidates (compass gait, biped: falling walkers among
// them): the first rejected candidate of a run paid its sensitivities (one_pass_unused counts
// those with the final point), the rest are plain, and the cycle is the central-difference
// search's.
TEST(OnePassSearch, RejectedCandidatesAreCountedAndTheCycleIsTheSame) {
  struct Guess {
    const char* model;
    double offset;  // added to every state of the default; the simplest walker: its usual guess
  };
  for (const Guess& g : {Guess{"simplest_walker", 0}, Guess{"compass_gait", 0.01},
                         Guess{"passive_biped", 0.01}}) {
    const char* name = g.model;
    SCOPED_TRACE(name);
    const auto model = BuiltinModels().Create(name);
    Eigen::VectorXd y = model->DefaultContinuousState();
    y.array() += g.offset;  // farther than the other tests' guesses
    if (g.offset == 0) {
      y[0] = 0.2;
      y[1] = -0.2;
    }
    const Eigen::VectorXd z = model->DefaultDiscreteState(), p = model->DefaultParameters();
    CycleOptions fd;
    fd.stride_map = Dopri5Map();
    fd.compute_floquet = false;
    CycleOptions o = fd;
    o.jacobian = CycleJacobian::kExact;
    const CycleResult one = FindCycle(*model, y, z, p, o);
    const CycleResult ref = FindCycle(*model, y, z, p, fd);
    std::printf("%s: %d iterations, %ld strides, %ld one-pass evaluations, %ld without a "
                "Jacobian (%s)\n",
                name, one.iterations, one.strides_simulated, one.one_pass_evaluations,
                one.one_pass_unused, one.solver_report.c_str());
    ASSERT_TRUE(one.converged()) << one.message;
    ASSERT_TRUE(ref.converged()) << ref.message;
    // After a rejected candidate the search evaluates plainly until it accepts one: some strides
    // are plain, the rest one-pass, and the last point is one-pass (the steps that converge are
    // accepted).
    EXPECT_LE(one.one_pass_evaluations, one.strides_simulated);
    EXPECT_GT(one.one_pass_evaluations, one.one_pass_unused);
    EXPECT_LT(MaxDiff(one.state, ref.state), 1e-8);
  }
}

}  // namespace
}  // namespace hybridgait
