#include "hybridgait/sim/simulator.h"

#include <cmath>
#include <cstdio>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "alloc_counter.h"
#include "forwarding_model.h"
#include "same_simulation.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/core/interrupt.h"
#include "test_models.h"

namespace hybridgait {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using testing::Ball;
using testing::Clocks;
using testing::Oscillator;
using testing::Dip;
using testing::Ramp;

Eigen::VectorXd Vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double a : v) x[i++] = a;
  return x;
}

const Eigen::VectorXd kNone(0);

// The event logic is the same over every integrator: run those tests for each.
class AllMethods : public ::testing::TestWithParam<IntegratorMethod> {
 protected:
  SimulatorOptions Options() const {
    SimulatorOptions o;
    o.method = GetParam();
    return o;
  }
};

// Event times of the bouncing ball against the closed form, over many bounces, for both
// integration methods. The error of a located event time is the integrator's error in h near the
// impact divided by the impact speed: bounded by a modest multiple of rtol times the time scale.
class BallEvents : public ::testing::TestWithParam<IntegratorMethod> {};

TEST_P(BallEvents, MatchClosedFormOverManyBounces) {
  const Ball ball;
  SimulatorOptions options;
  options.method = GetParam();
  Simulator sim(ball, options);
  const double g = 9.81, e = 0.9, h0 = 1.0;
  const int bounces = 40;
  const SimulationResult r = sim.Simulate(Vec({h0, 0.0}), kNone, Vec({g, e}), bounces);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.events.size(), bounces);
  // The completion message, as printf's %d and %.9g write it (the simulator formats it itself).
  char expected[128];
  std::snprintf(expected, sizeof expected, "completed %d strides in %.9g time units", bounces,
                r.t_final);
  EXPECT_EQ(r.message, expected);
  const SimulationResult one = sim.Simulate(Vec({h0, 0.0}), kNone, Vec({g, e}), 1);
  std::snprintf(expected, sizeof expected, "completed 1 stride in %.9g time units", one.t_final);
  EXPECT_EQ(one.message, expected);
  const double v1 = std::sqrt(2 * g * h0);
  double t_exact = std::sqrt(2 * h0 / g), v_exact = v1;
  const double tol = (GetParam() == IntegratorMethod::kBdf ? 1e5 : 1e3) * options.rtol;
  for (int k = 0; k < bounces; ++k) {
    EXPECT_NEAR(r.events[k].time, t_exact, tol * (1 + t_exact)) << "bounce " << k;
    EXPECT_NEAR(r.events.y_minus(k)[1], -v_exact, tol * v1) << "bounce " << k;
    EXPECT_NEAR(r.events.y_plus(k)[1], e * v_exact, tol * v1) << "bounce " << k;
    EXPECT_NEAR(r.events.y_minus(k)[0], 0.0, 1e-12);
    EXPECT_TRUE(r.events[k].ends_stride);
    EXPECT_FALSE(r.events[k].simultaneous);
    EXPECT_EQ(r.events[k].stride, k);
    v_exact *= e;
    t_exact += 2 * v_exact / g;
  }
  EXPECT_EQ(r.strides, bounces);
  EXPECT_GT(r.counters.steps, 0);
  EXPECT_GT(r.counters.rhs_evals, 0);
  EXPECT_GT(r.counters.root_evals, 0);
  EXPECT_EQ(r.counters.events, bounces);
}

INSTANTIATE_TEST_SUITE_P(Methods, BallEvents,
                         ::testing::Values(IntegratorMethod::kAdams, IntegratorMethod::kBdf,
                                           IntegratorMethod::kDopri5),
                         [](const auto& param_info) { return std::string(ToString(param_info.param)); });

TEST_P(AllMethods, BallChattersToRest) {
  const Ball ball;
  Simulator sim(ball, Options());
  const SimulationResult r = sim.Simulate(Vec({1.0, 0.0}), kNone, Vec({9.81, 0.5}), 100000);
  EXPECT_EQ(r.status, SimulationStatus::kChatter) << r.message;
  EXPECT_THAT(r.message, HasSubstr("chatter"));
  // Zeno time of the closed form: t1 (1 + 2e/(1-e)) with t1 = sqrt(2/g).
  const double zeno = std::sqrt(2 / 9.81) * (1 + 2 * 0.5 / (1 - 0.5));
  EXPECT_NEAR(r.t_final, zeno, 1e-3);
  EXPECT_LT(r.t_final, zeno);
  EXPECT_GT(r.events.size(), 15);
}

TEST_P(AllMethods, SimultaneousEventsAppliedByPriorityThenIndex) {
  for (const auto& [p0, p1, first] : {std::tuple{0, 0, 0}, std::tuple{0, 5, 1}, {3, 1, 0}}) {
    const Clocks clocks(p0, p1);
    Simulator sim(clocks, Options());
    const SimulationResult r = sim.Simulate(Vec({0.5, 0.5}), Vec({0, 0}), Vec({1.0, 1.0}), 1);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_EQ(r.events.size(), 2);
    EXPECT_EQ(r.events[0].event, first);
    EXPECT_EQ(r.events[1].event, 1 - first);
    EXPECT_TRUE(r.events[0].simultaneous);
    EXPECT_TRUE(r.events[1].simultaneous);
    EXPECT_NEAR(r.events[0].time, 0.5, 1e-9);
    EXPECT_DOUBLE_EQ(r.events[0].time, r.events[1].time);
    // The second jump saw the first one's discrete state: count = 1 + 10 * 1.
    EXPECT_DOUBLE_EQ(r.z_final[1 - first], 11.0);
    EXPECT_DOUBLE_EQ(r.z_final[first], 1.0);
  }
}

TEST_P(AllMethods, NearlySimultaneousWithinToleranceAndSeparateBeyond) {
  const Clocks clocks;
  SimulatorOptions options = Options();
  options.simultaneous_time_tol = 1e-6;
  Simulator sim(clocks, options);
  // 1e-8 apart: one group.
  SimulationResult r = sim.Simulate(Vec({0.5, 0.5 + 1e-8}), Vec({0, 0}), Vec({1.0, 1.0}), 1);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.events.size(), 2);
  EXPECT_TRUE(r.events[0].simultaneous);
  // 1e-3 apart, usually inside one integrator step: two events, each at its own time, in order.
  r = sim.Simulate(Vec({0.5 + 1e-3, 0.5}), Vec({0, 0}), Vec({1.0, 1.0}), 1);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.events.size(), 2);
  EXPECT_EQ(r.events[0].event, 1);
  EXPECT_NEAR(r.events[0].time, 0.5, 1e-9);
  EXPECT_EQ(r.events[1].event, 0);
  EXPECT_NEAR(r.events[1].time, 0.501, 1e-9);
  EXPECT_FALSE(r.events[0].simultaneous);
  EXPECT_FALSE(r.events[1].simultaneous);
}

TEST_P(AllMethods, NoSpuriousEventWhenRestartingOnTheGuard) {
  const Oscillator osc;
  Simulator sim(osc, Options());
  // Start on the guard (x = 0, moving up), and after every jump land on it again, exactly or
  // nudged to either side by round-off-sized amounts.
  for (double nudge : {0.0, -1e-15, 1e-15, -1e-13}) {
    const SimulationResult r = sim.Simulate(Vec({0.0, 1.0}), kNone, Vec({0.0, nudge}), 3);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_EQ(r.events.size(), 3) << "nudge " << nudge;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(r.events[k].time, 2 * M_PI * (k + 1), 1e-7) << "nudge " << nudge;
    }
  }
}

TEST_P(AllMethods, ArmedPastGuardIsNotAnEvent) {
  const Ramp ramp;
  SimulatorOptions options = Options();
  options.armed_past = ArmedPastPolicy::kStop;
  Simulator sim(ramp, options);
  SimulationResult r = sim.Simulate(Vec({-1.0}), kNone, Vec({0.5}), 1);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.events.size(), 1);
  EXPECT_NEAR(r.events[0].time, 1.5, 1e-10);
  EXPECT_EQ(r.counters.armed_past, 0);

  r = sim.Simulate(Vec({-1.0}), kNone, Vec({-0.5}), 1);
  EXPECT_EQ(r.status, SimulationStatus::kGuardArmedPast) << r.message;
  EXPECT_EQ(r.events.size(), 0);
  EXPECT_NEAR(r.t_final, 1.0, 1e-8);
  EXPECT_THAT(r.message, HasSubstr("event 'cross'"));
  EXPECT_THAT(r.message, HasSubstr("already past zero"));
}

TEST_P(AllMethods, ArmedPastGuardWaitsUntilItReturns) {
  // By default an event armed past its guard is held until it is back on its pre-crossing side.
  const Ramp ramp;
  Simulator sim(ramp, Options());
  SimulationResult r = sim.Simulate(Vec({-1.0}), kNone, Vec({-0.5}), 1);
  EXPECT_EQ(r.status, SimulationStatus::kNoEventBeforeTMax) << r.message;
  EXPECT_EQ(r.events.size(), 0);
  EXPECT_EQ(r.counters.armed_past, 1);

  // The flow is linear, so the integrators would take steps longer than the dip itself and see no
  // sign change at all; in a walker the dynamics keep the steps short. Limit them here.
  const Dip dip;
  SimulatorOptions options = Options();
  options.max_step = 0.05;
  Simulator dip_sim(dip, options);
  r = dip_sim.Simulate(Vec({-1.0}), kNone, kNone, 2);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.events.size(), 2);
  EXPECT_NEAR(r.events[0].time, 2.5, 1e-9);
  EXPECT_NEAR(r.events.y_minus(0)[0], 1.5, 1e-9);
  EXPECT_NEAR(r.events[1].time, 5.5, 1e-9);  // the wait ends with the stride
  EXPECT_EQ(r.counters.armed_past, 2);
  EXPECT_THAT(r.message, HasSubstr("foot scuffing ignored"));
}

TEST_P(AllMethods, InactiveEventNeverFires) {
  // The ramp's guard x - 0.5 crosses at t = 0.5 from x = -1 ... with offset -0.5 the crossing at
  // x = -0.5 happens while the event is inactive (x < 0) and must be ignored.
  const Ramp ramp;
  SimulatorOptions options = Options();
  options.t_max = 0.9;
  Simulator sim(ramp, options);
  const SimulationResult r = sim.Simulate(Vec({-1.0}), kNone, Vec({-0.5}), 1);
  EXPECT_EQ(r.status, SimulationStatus::kNoEventBeforeTMax) << r.message;
  EXPECT_EQ(r.events.size(), 0);
}

TEST_P(AllMethods, StopsAtTMaxWithStatus) {
  const Oscillator osc;
  SimulatorOptions options = Options();
  options.t_max = 3.0;
  Simulator sim(osc, options);
  const SimulationResult r = sim.Simulate(Vec({0.0, 1.0}), kNone, Vec({2.0, 0.0}), 1);
  EXPECT_EQ(r.status, SimulationStatus::kNoEventBeforeTMax);
  EXPECT_DOUBLE_EQ(r.t_final, 3.0);
  EXPECT_NEAR(r.y_final[0], std::sin(3.0), 1e-8);
  EXPECT_THAT(r.message, HasSubstr("t_max = 3"));
}

TEST_P(AllMethods, StopsAtMaxEvents) {
  const Clocks clocks;
  SimulatorOptions options = Options();
  options.max_events = 7;
  Simulator sim(clocks, options);
  // Clock 2 ticks 4x as often as clock 1; events never end enough strides.
  const SimulationResult r = sim.Simulate(Vec({10.0, 0.25}), Vec({0, 0}), Vec({100.0, 0.25}), 1);
  EXPECT_EQ(r.status, SimulationStatus::kMaxEvents) << r.message;
  EXPECT_EQ(r.events.size(), 7);
  EXPECT_NEAR(r.t_final, 7 * 0.25, 1e-9);
}

TEST_P(AllMethods, MaxStepsBoundsEachStrideOverAllItsEvents) {
  // Clock 2 ticks every 0.25 within clock 1's stride of 1.0; steps of at most 0.01 make about 25
  // steps between two events and about 100 per stride. A budget of 60 steps is more than any one
  // stretch between events takes, and less than the stride: it stops in the first stride.
  const Clocks clocks;
  SimulatorOptions options = Options();
  options.max_step = 0.01;
  options.max_steps = 60;
  Simulator sim(clocks, options);
  const Eigen::VectorXd y0 = Vec({1.0, 0.25}), z0 = Vec({0, 0}), p = Vec({1.0, 0.25});
  const SimulationResult r = sim.Simulate(y0, z0, p, 3);
  EXPECT_EQ(r.status, SimulationStatus::kIntegratorFailure) << r.message;
  EXPECT_EQ(r.strides, 0);
  EXPECT_GE(r.events.size(), 1);  // it got past events first
  EXPECT_LE(r.counters.steps, 60);
  EXPECT_THAT(r.message, HasSubstr("stride 0 of clocks took more than max_steps = 60 integrator steps"));
  EXPECT_THAT(r.message, HasSubstr("check the parameters"));
  // The budget is per stride: 150 steps let three strides of about 100 each complete.
  options.max_steps = 150;
  Simulator enough(clocks, options);
  const SimulationResult s = enough.Simulate(y0, z0, p, 3);
  EXPECT_EQ(s.status, SimulationStatus::kCompleted) << s.message;
  EXPECT_EQ(s.strides, 3);
  EXPECT_GT(s.counters.steps, 150);
}

TEST_P(AllMethods, AnInterruptStopsTheSimulationWithItsStatus) {
  const Clocks clocks;
  Simulator sim(clocks, Options());
  SetInterruptSignal(SIGINT);
  const SimulationResult r = sim.Simulate(Vec({1.0, 1e3}), Vec({0, 0}), Vec({1.0, 1e3}), 5);
  SetInterruptSignal(0);
  EXPECT_EQ(r.status, SimulationStatus::kInterrupted);
  EXPECT_STREQ(ToString(r.status), "interrupted");
  EXPECT_EQ(r.strides, 0);
  const SimulationResult after = sim.Simulate(Vec({1.0, 1e3}), Vec({0, 0}), Vec({1.0, 1e3}), 5);
  EXPECT_EQ(after.status, SimulationStatus::kCompleted) << after.message;
}

TEST_P(AllMethods, MaxEventsEqualToTheEventsOfTheRequestedStridesCompletes) {
  // Only clock 1 ticks (every 1.0) and each tick ends a stride: 5 strides are 5 events, so a
  // budget of 5 events is enough, and a budget of 4 stops after 4 with status max_events.
  const Clocks clocks;
  SimulatorOptions options = Options();
  options.max_events = 5;
  Simulator sim(clocks, options);
  const SimulationResult r = sim.Simulate(Vec({1.0, 1e3}), Vec({0, 0}), Vec({1.0, 1e3}), 5);
  EXPECT_EQ(r.status, SimulationStatus::kCompleted) << r.message;
  EXPECT_EQ(r.strides, 5);
  EXPECT_EQ(r.events.size(), 5);
  options.max_events = 4;
  Simulator short_budget(clocks, options);
  const SimulationResult s = short_budget.Simulate(Vec({1.0, 1e3}), Vec({0, 0}), Vec({1.0, 1e3}), 5);
  EXPECT_EQ(s.status, SimulationStatus::kMaxEvents) << s.message;
  EXPECT_EQ(s.strides, 4);  // every logged stride-ending event counts
  EXPECT_EQ(s.events.size(), 4);
}

TEST_P(AllMethods, SamplesOnTheGridAndAtEvents) {
  const Oscillator osc;
  SimulatorOptions options = Options();
  options.output_interval = 0.5;
  Simulator sim(osc, options);
  const SimulationResult r = sim.Simulate(Vec({0.0, 1.0}), kNone, Vec({0.0, 0.0}), 1);
  ASSERT_TRUE(r.ok());
  // 0, 0.5, ..., 6.0 (13 grid points), then both sides of the event at 2 pi.
  ASSERT_EQ(r.samples.size(), 13 + 2);
  for (int k = 0; k < 13; ++k) {
    EXPECT_DOUBLE_EQ(r.samples.t(k), 0.5 * k);
    EXPECT_NEAR(r.samples.y(k)[0], std::sin(0.5 * k), 1e-8);
    EXPECT_NEAR(r.samples.y(k)[1], std::cos(0.5 * k), 1e-8);
  }
  EXPECT_NEAR(r.samples.t(13), 2 * M_PI, 1e-8);
}

TEST_P(AllMethods, NoHeapAllocationPerStrideAfterTheFirst) {
  if (!hybridgait::testing::AllocationCounter::Available()) GTEST_SKIP() << "sanitizer build";
  const Ball ball;
  Simulator sim(ball, Options());
  SimulationResult result;
  const Eigen::VectorXd y0 = Vec({1.0, 0.0}), p = Vec({9.81, 0.9});
  sim.Simulate(y0, kNone, p, 3, &result);  // sizes the buffers
  hybridgait::testing::AllocationCounter counter;
  for (int i = 0; i < 20; ++i) sim.Simulate(y0, kNone, p, 3, &result);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(result.ok());
}

// Forwards to a model and counts the evaluations of its event functions at states where none of
// its events is active.
class CountInactiveGuards final : public hybridgait::testing::ForwardingModel {
 public:
  using ForwardingModel::ForwardingModel;
  void EventFunctions(double t, const double* y, const double* z, const double* p,
                      double* g) const override {
    bool any = false;
    for (int e = 0; e < ne(); ++e) any = any || base().EventActive(e, t, y, z, p);
    if (!any) ++inactive_calls;
    base().EventFunctions(t, y, z, p, g);
  }
  mutable long inactive_calls = 0;
};

// While every event is inactive the integrator is shown constants: the event functions are not
// evaluated (only the restart's own check at t = 0 sees the disarmed state), and the simulation is
// the same as with the functions evaluated.
TEST_P(AllMethods, EventFunctionsAreNotEvaluatedWhileEveryEventIsInactive) {
  const Ramp ramp;  // inactive while x < 0, from x = -1; the event at x = 0.5, t = 1.5
  const CountInactiveGuards counting(ramp);
  Simulator sim(counting, Options()), plain(ramp, Options());
  const Eigen::VectorXd y0 = Vec({-1.0}), p = Vec({0.5});
  const SimulationResult r = sim.Simulate(y0, kNone, p, 1);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.t_final, 1.5, 1e-6);
  EXPECT_EQ(counting.inactive_calls, 1);
  EXPECT_GT(r.counters.root_evals, 1);
  const SimulationResult q = plain.Simulate(y0, kNone, p, 1);
  EXPECT_EQ(r.t_final, q.t_final);
  EXPECT_EQ(r.y_final, q.y_final);
  EXPECT_EQ(r.counters.steps, q.counters.steps);
  EXPECT_EQ(r.counters.root_evals, q.counters.root_evals);
}

// x' = sqrt(1 - t): not finite once t > 1, with an event that never comes (x rising through 10).
class Singular final : public ModelImpl<Singular, 1, 1> {
 public:
  Singular()
      : ModelImpl("singular", "x' = sqrt(1 - t)",
                  Layout("continuous state", {{"x", "1", 0.0, ""}}), Layout("discrete state", {}),
                  Layout("parameter", {}), {{"never", Direction::kRising, 0, ""}}, {}) {}
  template <typename T>
  void Flow(double t, const T*, const double*, const double*, T* dydt) const {
    dydt[0] = T(std::sqrt(1.0 - t));
  }
  template <typename T>
  void Guards(double, const T* y, const double*, const double*, T* g) const {
    g[0] = y[0] - 10.0;
  }
  bool Active(int, double, const double*, const double*, const double*) const { return true; }
  template <typename T>
  bool Jump(int, double, const T* y, const double*, const double*, T* y_plus, double*) const {
    y_plus[0] = y[0];
    return true;
  }
};

// A flow that is not finite beyond t = 1 stops the simulation there with kNonFiniteState, on
// every integrator, whether the integrator tests the flow's values itself (Dormand-Prince with the
// model's BoundFlow) or the simulator tests them on every call (CVODE, or a model without one).
TEST_P(AllMethods, NonFiniteFlowStopsWithItsStatus) {
  const Singular singular;
  const hybridgait::testing::ForwardingModel plain(singular);
  for (const HybridModel* m : {static_cast<const HybridModel*>(&singular),
                               static_cast<const HybridModel*>(&plain)}) {
    SimulatorOptions o = Options();
    o.t_max = 5;
    Simulator sim(*m, o);
    const SimulationResult r = sim.Simulate(Vec({0.0}), kNone, kNone, 1);
    EXPECT_EQ(r.status, SimulationStatus::kNonFiniteState) << m->name() << ": " << r.message;
    EXPECT_THAT(r.message, HasSubstr("the flow map of singular produced a non-finite value"));
    EXPECT_GT(r.t_final, 0.99);
    EXPECT_LE(r.t_final, 1.0 + 1e-9);
    EXPECT_TRUE(r.y_final.allFinite());
  }
}

// Dormand-Prince calls a ModelImpl's BoundFlow instead of FlowMap through the simulator's
// callback: the same arithmetic, so the same simulation bit for bit as through a model that only
// has FlowMap (a forwarding model), step for step.
TEST(Simulator, DormandPrinceOnTheBoundFlowGivesWhatFlowMapGives) {
  const Ball ball;
  const Oscillator osc;
  const hybridgait::testing::ForwardingModel plain_ball(ball), plain_osc(osc);
  EXPECT_NE(ball.BoundFlow(), nullptr);
  EXPECT_EQ(plain_ball.BoundFlow(), nullptr);
  SimulatorOptions o;
  o.method = IntegratorMethod::kDopri5;
  const struct {
    const HybridModel* bound;
    const HybridModel* plain;
    Eigen::VectorXd y0, p;
    int strides;
  } cases[] = {{&ball, &plain_ball, Vec({1.0, 0.0}), Vec({9.81, 0.9}), 12},
               {&osc, &plain_osc, osc.DefaultContinuousState(), osc.DefaultParameters(), 3}};
  for (const auto& c : cases) {
    Simulator a(*c.bound, o), b(*c.plain, o);
    const SimulationResult ra = a.Simulate(c.y0, kNone, c.p, c.strides);
    const SimulationResult rb = b.Simulate(c.y0, kNone, c.p, c.strides);
    ASSERT_TRUE(ra.ok()) << ra.message;
    hybridgait::testing::ExpectSameSimulation(ra, rb);
  }
}

TEST_P(AllMethods, RepeatedSimulationsAreIdentical) {
  const Ball ball;
  Simulator sim(ball, Options());
  const Eigen::VectorXd y0 = Vec({1.0, 0.0}), p = Vec({9.81, 0.9});
  const SimulationResult a = sim.Simulate(y0, kNone, p, 5);
  const SimulationResult b = sim.Simulate(y0, kNone, p, 5);
  EXPECT_EQ(a.y_final, b.y_final);
  EXPECT_EQ(a.counters.steps, b.counters.steps);
  EXPECT_DOUBLE_EQ(a.StrideEndTime(4), b.StrideEndTime(4));
}

TEST(Simulator, RejectsInvalidOptionsAndInputsWithMessages) {
  const Ball ball;
  SimulatorOptions bad;
  bad.rtol = -1;
  EXPECT_THAT([&] { Simulator sim(ball, bad); },
              ThrowsMessage<InvalidArgument>(HasSubstr("rtol = -1 is invalid")));
  bad = SimulatorOptions();
  bad.t_max = 0;
  EXPECT_THAT([&] { Simulator sim(ball, bad); },
              ThrowsMessage<InvalidArgument>(HasSubstr("t_max = 0 is invalid")));
  Simulator sim(ball);
  const Eigen::VectorXd p = Vec({9.81, 0.9});
  EXPECT_THAT([&] { sim.Simulate(Vec({1.0}), kNone, p, 1); },
              ThrowsMessage<InvalidArgument>(HasSubstr("has 2 continuous states, got 1")));
  EXPECT_THAT([&] { sim.Simulate(Vec({NAN, 0.0}), kNone, p, 1); },
              ThrowsMessage<InvalidArgument>(HasSubstr("'h' of model ball is not finite")));
  EXPECT_THAT([&] { sim.Simulate(Vec({1.0, 0.0}), kNone, p, 0); },
              ThrowsMessage<InvalidArgument>(HasSubstr("strides = 0 is invalid")));
  EXPECT_THAT([&] { sim.Simulate(Vec({1.0, 0.0}), kNone, Vec({9.81, INFINITY}), 1); },
              ThrowsMessage<InvalidArgument>(HasSubstr("parameter 'e' of model ball")));
}

INSTANTIATE_TEST_SUITE_P(Methods, AllMethods,
                         ::testing::Values(IntegratorMethod::kAdams, IntegratorMethod::kBdf,
                                           IntegratorMethod::kDopri5),
                         [](const auto& param_info) { return std::string(ToString(param_info.param)); });

}  // namespace
}  // namespace hybridgait
