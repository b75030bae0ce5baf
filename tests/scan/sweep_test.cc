// Parameter sweeps: a one-parameter sweep of the simplest walker agrees point by point with the
// continuation over the same range (state, stride time, largest multiplier, stability); a
// two-parameter grid is the same on 1 and 2 threads and after a resume; bad grids throw.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "builtin_models.h"
#include "hybridgait/continuation/continuation.h"
#include "hybridgait/continuation/limit_cycle_problem.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/scan/sweep.h"

namespace hybridgait {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(SweepValues, LinearAndLogIncludeTheEnds) {
  EXPECT_EQ(LinearValues(0.0, 1.0, 5), (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
  const std::vector<double> g = LogValues(1e-3, 1e-1, 3);
  EXPECT_EQ(g.front(), 1e-3);
  EXPECT_NEAR(g[1], 1e-2, 1e-17);
  EXPECT_EQ(g.back(), 1e-1);
  const std::vector<double> n = LogValues(-4.0, -1.0, 3);
  EXPECT_NEAR(n[1], -2.0, 1e-15);
}

SimulatorOptions Tight() {
  SimulatorOptions s;
  s.rtol = 1e-10;
  s.atol = 1e-12;
  return s;
}

TEST(Sweep, OneParameterAgreesPointByPointWithContinuation) {
  const auto m = BuiltinModels().Create("simplest_walker");
  LimitCycleProblemOptions lo;
  lo.parameter = "slope";
  lo.stride_map.simulator = Tight();
  LimitCycleProblem problem(*m, lo);
  ContinuationOptions co;
  co.residual_tolerance = 1e-9;
  co.initial_step = 0.001;
  co.max_step = 0.002;
  co.target = 0.013;
  const ContinuationResult branch =
      Continue(problem, problem.FreeCoordinates(m->DefaultContinuousState()), 0.009, co);
  ASSERT_EQ(branch.status, ContinuationStatus::kReachedEnd) << branch.message;
  ASSERT_GE(branch.branch.points.size(), 3u);

  SweepOptions so;
  SweepAxis axis{"slope", {}};
  for (const BranchPoint& pt : branch.branch.points) axis.values.push_back(pt.parameter);
  so.axes = {axis};
  so.cycle.stride_map.simulator = Tight();
  so.cycle.residual_tolerance = 1e-10;
  const SweepResult r = Sweep(*m, m->DefaultContinuousState(), m->DefaultDiscreteState(),
                              m->DefaultParameters(), so);
  ASSERT_EQ(r.points.size(), branch.branch.points.size());
  EXPECT_EQ(r.output_names.front(), "stride_time");
  EXPECT_EQ(r.output_names, branch.branch.output_names);  // the model's stride outputs, in order
  for (size_t k = 0; k < r.points.size(); ++k) {
    const SweepPoint& s = r.points[k];
    const BranchPoint& c = branch.branch.points[k];
    SCOPED_TRACE("slope " + std::to_string(c.parameter));
    ASSERT_TRUE(s.converged()) << s.message;
    EXPECT_EQ(s.values[0], c.parameter);
    EXPECT_EQ(s.start, k == 0 ? SweepStart::kGuess : SweepStart::kNeighbour);
    // Both solve P(x) = x to ~1e-9 with a contraction: the states agree to ~1e-8.
    for (int i = 0; i < m->ny(); ++i) EXPECT_NEAR(s.state[i], c.data.state[i], 1e-7) << i;
    EXPECT_NEAR(s.outputs[0], c.data.outputs[0], 1e-7);  // stride_time
    // Multipliers: Floquet by differences of the stride map against the continuation's Jacobian.
    ASSERT_TRUE(c.has_multipliers);
    EXPECT_NEAR(s.max_abs_multiplier, c.MaxAbsMultiplier(), 1e-5);
    EXPECT_EQ(s.stable, c.stable);
    ASSERT_EQ(s.multipliers.size(), static_cast<size_t>(c.multipliers.size()));
  }
}

// The compass gait over slope and leg mass (hip mass 10 kg): a small grid, every point converged.
SweepOptions CompassGrid() {
  SweepOptions o;
  o.axes = {{"slope", LinearValues(0.045, 0.055, 3)}, {"m", {5.0, 5.5}}};
  return o;
}

TEST(Sweep, TwoParametersSameOnAnyThreadCountAndAfterResume) {
  const auto m = BuiltinModels().Create("compass_gait");
  SweepOptions o = CompassGrid();
  const Eigen::VectorXd y = m->DefaultContinuousState(), z = m->DefaultDiscreteState(),
                        p = m->DefaultParameters();
  o.threads = 1;
  const SweepResult one = Sweep(*m, y, z, p, o);
  o.threads = 2;
  long reported = 0;
  GridControl<SweepPoint> control;
  control.on_point = [&](long, const SweepPoint&) { ++reported; };
  const SweepResult two = Sweep(*m, y, z, p, o, control);
  EXPECT_EQ(reported, 6);
  ASSERT_EQ(one.points.size(), 6u);
  for (size_t k = 0; k < one.points.size(); ++k) {
    EXPECT_TRUE(one.points[k].converged()) << k << one.points[k].message;
    EXPECT_EQ(one.points[k].state, two.points[k].state) << k;  // bit for bit
    EXPECT_EQ(one.points[k].max_abs_multiplier, two.points[k].max_abs_multiplier) << k;
    EXPECT_EQ(one.points[k].start, two.points[k].start) << k;
  }
  // Point k = j * 3 + i at (slope_i, m_j); row 1 starts from column 0's point 3.
  EXPECT_EQ(one.points[4].values, (std::vector<double>{0.05, 5.5}));
  EXPECT_EQ(one.points[0].start, SweepStart::kGuess);
  EXPECT_EQ(one.points[3].start, SweepStart::kNeighbour);
  // Resume: points 0, 1 and 3 given as done, the rest computed from them: the same result.
  GridControl<SweepPoint> resume;
  resume.done = {1, 1, 0, 1, 0, 0};
  std::vector<SweepPoint> given = one.points;
  for (size_t k = 0; k < given.size(); ++k) {
    if (!resume.done[k]) given[k] = SweepPoint{};
  }
  const SweepResult resumed = Sweep(*m, y, z, p, o, resume, &given);
  for (size_t k = 0; k < one.points.size(); ++k) {
    EXPECT_EQ(one.points[k].state, resumed.points[k].state) << k;
  }
  EXPECT_LT(resumed.strides_simulated, one.strides_simulated);
}

TEST(Sweep, BadGridsThrowNamingTheFix) {
  const auto m = BuiltinModels().Create("simplest_walker");
  const Eigen::VectorXd y = m->DefaultContinuousState(), z = m->DefaultDiscreteState(),
                        p = m->DefaultParameters();
  SweepOptions o;
  EXPECT_THAT([&] { Sweep(*m, y, z, p, o); }, ThrowsMessage<InvalidArgument>(HasSubstr("one or two")));
  o.axes = {{"slope", {}}};
  EXPECT_THAT([&] { Sweep(*m, y, z, p, o); }, ThrowsMessage<InvalidArgument>(HasSubstr("no values")));
  o.axes = {{"slope", {0.01, 0.01}}};
  EXPECT_THAT([&] { Sweep(*m, y, z, p, o); }, ThrowsMessage<InvalidArgument>(HasSubstr("given twice")));
  o.axes = {{"slope", LinearValues(0.001, 0.01, 50)}, {"slope", {0.1}}};
  EXPECT_THAT([&] { Sweep(*m, y, z, p, o); }, ThrowsMessage<InvalidArgument>(HasSubstr("swept twice")));
  o.axes = {{"slope", LinearValues(0.001, 0.01, 50)}};
  o.max_points = 10;
  EXPECT_THAT([&] { Sweep(*m, y, z, p, o); }, ThrowsMessage<InvalidArgument>(HasSubstr("more than max_points")));
  o.max_points = 100;
  o.axes = {{"slop", {0.01}}};
  EXPECT_THROW(Sweep(*m, y, z, p, o), UnknownName);
  o.axes = {{"slope", {0.01, 2.0}}};
  EXPECT_THAT([&] { Sweep(*m, y, z, p, o); }, ThrowsMessage<InvalidArgument>(HasSubstr("'slope' = 2")));
}

}  // namespace
}  // namespace hybridgait
