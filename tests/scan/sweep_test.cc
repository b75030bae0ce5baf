// Parameter sweeps: a one-parameter sweep of the simplest walker agrees point by point with the
// continuation over the same range (state, stride time, largest multiplier, stability); a
// two-parameter grid is the same on 1 and 2 threads and after a resume; a one-parameter sweep, cut
// into blocks, is the same on 1 and 2 threads and split over two processes; bad grids throw.
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <thread>
#include <tuple>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "builtin_models.h"
#include "hybridgait/continuation/continuation.h"
#include "hybridgait/continuation/limit_cycle_problem.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/scan/basin.h"
#include "hybridgait/scan/orbit_diagram.h"
#include "hybridgait/scan/parallel.h"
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
// The sweep `o` on one thread and on two (`o` is left at two), and the points the two-thread run
// reported as they came.
struct OneAndTwo {
  SweepResult one, two;
  long reported = 0;
};
OneAndTwo OnOneAndTwoThreads(const HybridModel& m, const Eigen::VectorXd& y,
                             const Eigen::VectorXd& z, const Eigen::VectorXd& p, SweepOptions* o) {
  OneAndTwo r;
  o->threads = 1;
  r.one = Sweep(m, y, z, p, *o);
  o->threads = 2;
  GridControl<SweepPoint> control;
  control.on_point = [&](long, const SweepPoint&) { ++r.reported; };
  r.two = Sweep(m, y, z, p, *o, control);
  return r;
}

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
  const auto [one, two, reported] = OnOneAndTwoThreads(*m, y, z, p, &o);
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

// Two processes (here: two threads, each its own sweep on one thread) sharing the sweep's rows of
// `row_length` points alternately, the column's start handed from one to the other as the MPI
// split does; each process' result and the points it reported.
void TwoProcesses(const HybridModel& m, const Eigen::VectorXd& y, const Eigen::VectorXd& z,
                  const Eigen::VectorXd& p, const SweepOptions& o, long row_length,
                  SweepResult halves[2], std::vector<long> done[2]) {
  struct Channel {
    std::mutex mutex;
    std::condition_variable ready;
    std::deque<std::tuple<long, long, SweepPoint>> messages;
  };
  Channel to[2];
  std::thread processes[2];
  for (int r = 0; r < 2; ++r) {
    processes[r] = std::thread([&, r] {
      GridControl<SweepPoint> c;
      c.mine = [r, row_length](long k) { return (k / row_length) % 2 == r; };
      c.on_point = [&, r](long k, const SweepPoint&) { done[r].push_back(k); };
      c.send_start = [&, r](long next, long start, const SweepPoint* point) {
        std::lock_guard<std::mutex> lock(to[1 - r].mutex);
        to[1 - r].messages.emplace_back(next, start, point ? *point : SweepPoint{});
        to[1 - r].ready.notify_all();
      };
      c.receive_start = [&, r](long next, SweepPoint* point) {
        std::unique_lock<std::mutex> lock(to[r].mutex);
        to[r].ready.wait(lock, [&] { return !to[r].messages.empty(); });
        auto [n, start, pt] = std::move(to[r].messages.front());
        to[r].messages.pop_front();
        EXPECT_EQ(n, next);
        *point = std::move(pt);
        return start;
      };
      SweepOptions single = o;
      single.threads = 1;
      halves[r] = Sweep(m, y, z, p, single, c);
    });
  }
  for (std::thread& t : processes) t.join();
  std::sort(done[0].begin(), done[0].end());
  std::sort(done[1].begin(), done[1].end());
}

// A process' share of whole rows (as the MPI split gives): its rows as on one process, every column
// point computed too (every row starts from it), nothing else; with the column's start handed on
// between processes, each column point once; an exception thrown while a point
// is reported stops every worker and reaches the caller.
TEST(Sweep, ShareOfRowsIsTheSameAndAnExceptionStopsTheWorkers) {
  const auto m = BuiltinModels().Create("compass_gait");
  SweepOptions o = CompassGrid();
  o.axes[1].values = {5.0, 5.5, 6.0};  // 3 x 3
  const Eigen::VectorXd y = m->DefaultContinuousState(), z = m->DefaultDiscreteState(),
                        p = m->DefaultParameters();
  o.threads = 1;
  const SweepResult one = Sweep(*m, y, z, p, o);
  o.threads = 2;
  GridControl<SweepPoint> share;
  share.mine = [](long k) { return (k / 3) % 2 == 1; };  // row 1 only
  std::vector<long> reported;
  share.on_point = [&](long k, const SweepPoint&) { reported.push_back(k); };
  const SweepResult part = Sweep(*m, y, z, p, o, share);
  std::sort(reported.begin(), reported.end());
  EXPECT_EQ(reported, (std::vector<long>{3, 4, 5}));  // its own points only
  for (long k : {0L, 3L, 4L, 5L, 6L}) {  // the column and row 1
    EXPECT_EQ(part.points[static_cast<size_t>(k)].state, one.points[static_cast<size_t>(k)].state) << k;
  }
  for (long k : {1L, 2L, 7L, 8L}) EXPECT_EQ(part.points[static_cast<size_t>(k)].state.size(), 0) << k;

  // Two processes (here: two threads, each its own sweep) that hand the column's start on: each
  // column point is computed once, by the process of its row, and every point is as on one process;
  // the strides of the two add up to the one process' (no point computed twice).
  SweepResult halves[2];
  std::vector<long> done[2];
  TwoProcesses(*m, y, z, p, o, 3, halves, done);
  EXPECT_EQ(done[0], (std::vector<long>{0, 1, 2, 6, 7, 8}));
  EXPECT_EQ(done[1], (std::vector<long>{3, 4, 5}));
  EXPECT_EQ(halves[0].strides_simulated + halves[1].strides_simulated, one.strides_simulated);
  for (long k = 0; k < 9; ++k) {
    const SweepResult& h = halves[(k / 3) % 2];
    EXPECT_EQ(h.points[static_cast<size_t>(k)].state, one.points[static_cast<size_t>(k)].state) << k;
    EXPECT_EQ(h.points[static_cast<size_t>(k)].start, one.points[static_cast<size_t>(k)].start) << k;
  }

  GridControl<SweepPoint> failing;
  long calls = 0;
  failing.on_point = [&](long, const SweepPoint&) {
    if (++calls == 2) throw Error("stop here");
  };
  EXPECT_THAT([&] { Sweep(*m, y, z, p, o, failing); }, ThrowsMessage<Error>(HasSubstr("stop here")));
  // The other worker finishes the point it is on (and, if it takes the next one before the thrower
  // has set the stop, one more), then stops: far from the 9 points of the whole grid.
  EXPECT_LT(calls, 9);
}

// A one-parameter sweep runs on every worker: cut into blocks of SweepRowLength values (fixed by
// the grid), each block's first point from the previous block's first point and the block filled
// from its first point. The same bit for bit on 1 and 2 threads and over two processes (blocks
// shared alternately), every point computed once (the strides add up), each block's first point
// warm-started from the block before.
TEST(Sweep, OneParameterSweepIsCutIntoBlocksAndTheSameOnAnyWorkers) {
  SweepOptions rows;
  rows.axes = {{"slope", LinearValues(0.004, 0.012, 10)}};
  EXPECT_EQ(SweepRowLength(rows), 4);  // the least b with b * b >= 10
  rows.axes[0].values.resize(9);
  EXPECT_EQ(SweepRowLength(rows), 3);
  rows.axes[0].values.resize(2);
  EXPECT_EQ(SweepRowLength(rows), 2);  // one block
  rows.axes[0].values.resize(1);
  EXPECT_EQ(SweepRowLength(rows), 1);
  EXPECT_EQ(SweepRowLength(CompassGrid()), 3);  // two parameters: the rows of the grid

  const auto m = BuiltinModels().Create("simplest_walker");
  const Eigen::VectorXd y = m->DefaultContinuousState(), z = m->DefaultDiscreteState(),
                        p = m->DefaultParameters();
  SweepOptions o;
  o.axes = {{"slope", LinearValues(0.008, 0.013, 10)}};  // blocks {0..3}, {4..7}, {8, 9}
  o.cycle.stride_map.simulator = Tight();
  const auto [one, two, reported] = OnOneAndTwoThreads(*m, y, z, p, &o);
  EXPECT_EQ(reported, 10);
  EXPECT_EQ(two.strides_simulated, one.strides_simulated);
  SweepResult halves[2];
  std::vector<long> done[2];
  TwoProcesses(*m, y, z, p, o, SweepRowLength(o), halves, done);
  EXPECT_EQ(done[0], (std::vector<long>{0, 1, 2, 3, 8, 9}));
  EXPECT_EQ(done[1], (std::vector<long>{4, 5, 6, 7}));
  EXPECT_EQ(halves[0].strides_simulated + halves[1].strides_simulated, one.strides_simulated);
  ASSERT_EQ(one.points.size(), 10u);
  for (size_t k = 0; k < one.points.size(); ++k) {
    SCOPED_TRACE("point " + std::to_string(k));
    const SweepPoint& a = one.points[k];
    ASSERT_TRUE(a.converged()) << a.message;
    EXPECT_EQ(a.values[0], o.axes[0].values[k]);
    EXPECT_EQ(a.start, k == 0 ? SweepStart::kGuess : SweepStart::kNeighbour);
    const SweepResult& half = halves[(k / 4) % 2];
    for (const SweepPoint* b : {&two.points[k], &half.points[k]}) {
      EXPECT_EQ(a.state, b->state);  // bit for bit
      EXPECT_EQ(a.max_abs_multiplier, b->max_abs_multiplier);
      EXPECT_EQ(a.iterations, b->iterations);
      EXPECT_EQ(a.start, b->start);
    }
  }
  // Block 1's first point starts from block 0's first point: the same search, on its own, gives
  // the same cycle in as many iterations.
  CycleOptions co = o.cycle;
  co.compute_floquet = true;
  CycleFinder finder(*m, co);
  Eigen::VectorXd p4 = p;
  p4[m->parameters().IndexOf("slope")] = o.axes[0].values[4];
  const CycleResult again = finder.Find(one.points[0].state, one.points[0].discrete_state, p4);
  ASSERT_TRUE(again.converged());
  EXPECT_EQ(again.iterations, one.points[4].iterations);
  for (int i = 0; i < m->ny(); ++i) EXPECT_NEAR(again.state[i], one.points[4].state[i], 1e-12) << i;
}

TEST(GridSize, OneRuleForEveryGridJob) {
  EXPECT_EQ(GridSizeProblem(100, 100), "");
  EXPECT_THAT(GridSizeProblem(101, 100), HasSubstr("the grid has 101 points, more than max_points = 100"));
  EXPECT_THAT(GridSizeProblem(1, 0), HasSubstr("max_points = 0 is out of range; use 1 to 10^7"));
  std::string why;
  BasinOptions basin;
  basin.x_state = "theta";
  basin.y_state = "dtheta";
  basin.x_hi = basin.y_hi = 1;
  basin.nx = basin.ny = 3;
  basin.max_points = 8;
  EXPECT_FALSE(basin.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("basin: the grid has 9 points, more than max_points = 8"));
  OrbitDiagramOptions orbit;
  orbit.parameter = "slope";
  orbit.values = {0.01, 0.02, 0.03};
  orbit.max_points = 2;
  EXPECT_FALSE(orbit.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("orbit diagram: the grid has 3 points, more than max_points = 2"));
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
