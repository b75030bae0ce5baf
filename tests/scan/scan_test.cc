// The scan layer: ParallelFor, period detection, the simplest walker's orbit diagram (period one,
// then two, then four, on the way to chaos, with the first doubling where continuation puts it),
// and the passive biped's basin of attraction; results identical on 1 and 2 threads.
#include <atomic>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "builtin_models.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/scan/basin.h"
#include "hybridgait/scan/orbit_diagram.h"
#include "hybridgait/scan/parallel.h"

namespace hybridgait {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using Vec = Eigen::VectorXd;

TEST(ParallelFor, EveryIndexOnceOnEveryWorkerCount) {
  for (int threads : {1, 2, 3, 8}) {
    std::vector<std::atomic<int>> hits(97);
    ParallelFor(97, threads, [&](int worker, long i) {
      EXPECT_LT(worker, WorkerCount(threads, 97));
      ++hits[static_cast<size_t>(i)];
    });
    for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  }
  EXPECT_EQ(WorkerCount(8, 3), 3);
  EXPECT_GE(WorkerCount(0, 100), 1);
  ParallelFor(0, 2, [](int, long) { FAIL() << "no points, no calls"; });
}

TEST(ParallelFor, TheFirstExceptionReachesTheCaller) {
  EXPECT_THROW(ParallelFor(50, 2,
                           [](int, long i) {
                             if (i == 7) throw std::runtime_error("point 7");
                           }),
               std::runtime_error);
}

TEST(DetectPeriod, SmallestPeriodOrNone) {
  Eigen::MatrixXd s(1, 12);
  for (int c = 0; c < 12; ++c) s(0, c) = (c % 4 == 0) ? 1.0 : (c % 2 == 0 ? 2.0 : 3.0);  // 1 3 2 3
  EXPECT_EQ(DetectPeriod(s, 6, 1e-9), 4);
  s.setConstant(0.5);
  EXPECT_EQ(DetectPeriod(s, 6, 1e-9), 1);
  for (int c = 0; c < 12; ++c) s(0, c) = std::sin(1.0 + c);  // no period
  EXPECT_EQ(DetectPeriod(s, 6, 1e-9), 0);
}

OrbitDiagramOptions WalkerDiagram(std::vector<double> slopes) {
  OrbitDiagramOptions o;
  o.parameter = "slope";
  o.values = std::move(slopes);
  o.transient_strides = 600;
  o.recorded_strides = 64;
  o.tolerance = 1e-6;
  o.max_period = 16;
  return o;
}

TEST(OrbitDiagram, SimplestWalkerPeriodDoublesOnTheWayToChaos) {
  const auto m = BuiltinModels().Create("simplest_walker");
  // Garcia et al.'s sweep: each slope starts where the previous one ended.
  const std::vector<double> slopes = {0.009,  0.011,  0.013, 0.014,  0.0145, 0.015,
                                     0.0155, 0.016,  0.017, 0.0175, 0.018,  0.0185};
  OrbitDiagramOptions o = WalkerDiagram(slopes);
  o.follow = true;
  const OrbitDiagramResult r =
      OrbitDiagram(*m, m->DefaultContinuousState(), m->DefaultDiscreteState(), m->DefaultParameters(), o);
  ASSERT_EQ(r.points.size(), o.values.size());
  EXPECT_EQ(r.coordinates, (std::vector<std::string>{"theta", "dtheta"}));
  for (const OrbitDiagramPoint& pt : r.points) {
    std::printf("slope %.4f: %s, period %d, %d strides %s\n", pt.value, ToString(pt.status),
                pt.period, pt.strides, pt.message.c_str());
  }
  // Continuation locates the first period doubling at slope 0.0150884 (README): period one up
  // to 0.0150, two from 0.0155; then four, and chaos (no period up to 16) or a fall at the end.
  int first_two = -1, first_four = -1;
  for (size_t i = 0; i < r.points.size(); ++i) {
    const OrbitDiagramPoint& pt = r.points[i];
    if (pt.value < 0.01505) {
      EXPECT_EQ(pt.period, 1) << pt.value;
    }
    if (pt.period == 2 && first_two < 0) first_two = static_cast<int>(i);
    if (pt.period == 4 && first_four < 0) first_four = static_cast<int>(i);
  }
  ASSERT_GE(first_two, 0);
  EXPECT_NEAR(r.points[static_cast<size_t>(first_two)].value, 0.0155, 1e-9);
  ASSERT_GT(first_four, first_two);
  EXPECT_NE(r.points.back().status, OrbitStatus::kPeriodic);
  // The period-one state at 0.009 is the long-period gait of the README.
  EXPECT_NEAR(r.points[0].states(0, 0), 0.20031090049483, 1e-6);
}

TEST(OrbitDiagram, ResultsDoNotDependOnTheThreadCount) {
  const auto m = BuiltinModels().Create("simplest_walker");
  OrbitDiagramOptions o = WalkerDiagram({0.010, 0.012, 0.014, 0.016, 0.0175, 0.0185});
  o.transient_strides = 100;
  o.threads = 1;
  const Vec y = m->DefaultContinuousState(), z = m->DefaultDiscreteState(), p = m->DefaultParameters();
  const OrbitDiagramResult a = OrbitDiagram(*m, y, z, p, o);
  o.threads = 2;
  const OrbitDiagramResult b = OrbitDiagram(*m, y, z, p, o);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].status, b.points[i].status);
    EXPECT_EQ(a.points[i].states, b.points[i].states) << i;  // bit for bit
  }
  EXPECT_EQ(a.strides_simulated, b.strides_simulated);
}

TEST(OrbitDiagram, BadOptionsThrowBeforeAnyWork) {
  const auto m = BuiltinModels().Create("simplest_walker");
  const Vec y = m->DefaultContinuousState(), z = m->DefaultDiscreteState(), p = m->DefaultParameters();
  OrbitDiagramOptions o = WalkerDiagram({});
  EXPECT_THAT([&] { OrbitDiagram(*m, y, z, p, o); },
              ThrowsMessage<InvalidArgument>(HasSubstr("no parameter values")));
  o = WalkerDiagram({0.01, std::nan("")});
  EXPECT_THAT([&] { OrbitDiagram(*m, y, z, p, o); }, ThrowsMessage<InvalidArgument>(HasSubstr("not finite")));
  o = WalkerDiagram({0.01});
  o.parameter = "slop";
  EXPECT_THROW(OrbitDiagram(*m, y, z, p, o), UnknownName);
  o = WalkerDiagram({0.01, 2.0});  // slope out of the model's range (-pi/2, pi/2)
  EXPECT_THAT([&] { OrbitDiagram(*m, y, z, p, o); }, ThrowsMessage<InvalidArgument>(HasSubstr("'slope' = 2")));
  o = WalkerDiagram({0.01});
  o.max_period = 40;  // more than recorded_strides / 2
  EXPECT_THAT([&] { OrbitDiagram(*m, y, z, p, o); }, ThrowsMessage<InvalidArgument>(HasSubstr("max_period")));
}

// The passive biped's cycle at 1 degree and a basin grid over its two rates, centred on it.
struct BipedBasin {
  std::unique_ptr<HybridModel> m = BuiltinModels().Create("passive_biped");
  Vec z = m->DefaultDiscreteState(), p = m->DefaultParameters();
  CycleResult cycle = FindCycle(*m, m->DefaultContinuousState(), z, p, [] {
    CycleOptions o;
    o.compute_floquet = false;
    return o;
  }());
  BasinOptions Options(int n) const {
    BasinOptions o;
    o.x_state = "dgamma";
    o.y_state = "dalpha";
    const double dg = cycle.state[1], da = cycle.state[3];
    o.x_lo = dg - 0.12;
    o.x_hi = dg + 0.12;
    o.y_lo = da - 0.2;
    o.y_hi = da + 0.2;
    o.nx = o.ny = n;
    o.max_strides = 60;
    o.tolerance = 1e-6;
    return o;
  }
};

TEST(Basin, PassiveBipedReturnsNearItsCycleAndFallsFarFromIt) {
  const BipedBasin b;
  ASSERT_TRUE(b.cycle.converged()) << b.cycle.message;
  const BasinResult r = Basin(*b.m, b.cycle.state, b.z, b.p, b.Options(7));
  ASSERT_EQ(r.cells.size(), 49u);
  int counts[4] = {0, 0, 0, 0};
  for (const BasinCell& c : r.cells) ++counts[static_cast<int>(c.outcome)];
  std::printf("7 x 7: returns %d, falls %d, other gait %d, undecided %d; fraction %.4f\n", counts[0],
              counts[1], counts[2], counts[3], r.return_fraction);
  for (int j = 6; j >= 0; --j) {
    for (int i = 0; i < 7; ++i) std::printf("%c", "RFOU"[static_cast<int>(r.cells[j * 7 + i].outcome)]);
    std::printf("\n");
  }
  const BasinCell& centre = r.cells[3 * 7 + 3];  // the cycle itself
  EXPECT_EQ(centre.outcome, BasinOutcome::kReturns);
  EXPECT_EQ(centre.strides, 1);
  // Its neighbours return too; some corners of the grid fall.
  for (int dj : {-1, 1}) {
    for (int di : {-1, 1}) {
      EXPECT_EQ(r.cells[(3 + dj) * 7 + 3 + di].outcome, BasinOutcome::kReturns);
    }
  }
  EXPECT_GT(counts[static_cast<int>(BasinOutcome::kFalls)], 0);
  EXPECT_GT(r.return_fraction, 0.05);
  EXPECT_LT(r.return_fraction, 0.95);
  for (const BasinCell& c : r.cells) {
    if (c.outcome == BasinOutcome::kFalls) {
      EXPECT_FALSE(c.message.empty());
    }
  }
  // Refined (13 x 13, every 7 x 7 point kept): the same outcome at the shared points, and an area
  // fraction that moves by less than the coarse grid's cell (1 / 6 of each axis).
  const BasinResult fine = Basin(*b.m, b.cycle.state, b.z, b.p, b.Options(13));
  int differ = 0;
  for (int j = 0; j < 7; ++j) {
    for (int i = 0; i < 7; ++i) differ += r.cells[j * 7 + i].outcome != fine.cells[2 * j * 13 + 2 * i].outcome;
  }
  EXPECT_EQ(differ, 0);
  std::printf("13 x 13: fraction %.4f\n", fine.return_fraction);
  EXPECT_LT(std::abs(fine.return_fraction - r.return_fraction), 1.0 / 6);
}

TEST(Basin, ResultsDoNotDependOnTheThreadCount) {
  const BipedBasin b;
  ASSERT_TRUE(b.cycle.converged());
  BasinOptions o = b.Options(5);
  o.threads = 1;
  const BasinResult one = Basin(*b.m, b.cycle.state, b.z, b.p, o);
  o.threads = 2;
  const BasinResult two = Basin(*b.m, b.cycle.state, b.z, b.p, o);
  ASSERT_EQ(one.cells.size(), two.cells.size());
  for (size_t i = 0; i < one.cells.size(); ++i) {
    EXPECT_EQ(one.cells[i].outcome, two.cells[i].outcome);
    EXPECT_EQ(one.cells[i].strides, two.cells[i].strides);
    EXPECT_EQ(one.cells[i].final_state, two.cells[i].final_state) << i;
  }
}

TEST(Basin, BadCoordinatesAndGridsThrowNamingTheFix) {
  const BipedBasin b;
  BasinOptions o = b.Options(5);
  o.x_state = "dgama";
  EXPECT_THROW(Basin(*b.m, b.cycle.state, b.z, b.p, o), UnknownName);
  o = b.Options(5);
  o.y_state = o.x_state;
  EXPECT_THAT([&] { Basin(*b.m, b.cycle.state, b.z, b.p, o); },
              ThrowsMessage<InvalidArgument>(HasSubstr("two different coordinates")));
  o = b.Options(5);
  std::swap(o.x_lo, o.x_hi);
  EXPECT_THAT([&] { Basin(*b.m, b.cycle.state, b.z, b.p, o); }, ThrowsMessage<InvalidArgument>(HasSubstr("inverted")));
  o = b.Options(5);
  o.nx = 1;
  EXPECT_THAT([&] { Basin(*b.m, b.cycle.state, b.z, b.p, o); }, ThrowsMessage<InvalidArgument>(HasSubstr("grid")));
  // A dependent coordinate of the simplest walker's section is not a basin axis.
  const auto sw = BuiltinModels().Create("simplest_walker");
  BasinOptions s;
  s.x_state = "theta";
  s.y_state = "phi";
  s.x_lo = 0.1;
  s.x_hi = 0.3;
  s.y_lo = 0.2;
  s.y_hi = 0.6;
  EXPECT_THAT([&] { Basin(*sw, sw->DefaultContinuousState(), sw->DefaultDiscreteState(), sw->DefaultParameters(), s); },
              ThrowsMessage<InvalidArgument>(HasSubstr("'phi' is not a coordinate of the section")));
}

}  // namespace
}  // namespace hybridgait
