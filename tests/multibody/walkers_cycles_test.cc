// Limit cycles of passive_biped and compass_gait with the cycles layer (Ceres on the stride map),
// checked independently by re-simulating the cycle stride and, for the compass gait, against the
// gait the simulation settles onto.
#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>
#include <iostream>

#include <gtest/gtest.h>

#include "compass_gait/compass_gait.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/sim/simulator.h"
#include "passive_biped/passive_biped.h"

namespace hybridgait {
namespace {

using Vec = Eigen::VectorXd;

// By decreasing modulus, then decreasing imaginary part (a fixed order for conjugate pairs).
std::vector<std::complex<double>> Sorted(std::vector<std::complex<double>> v) {
  std::sort(v.begin(), v.end(), [](const std::complex<double>& x, const std::complex<double>& y) {
    if (std::abs(std::abs(x) - std::abs(y)) > 1e-7) return std::abs(x) > std::abs(y);
    return x.imag() > y.imag();
  });
  return v;
}

// The non-trivial multipliers of `f`, sorted, against `expected` (sorted the same way) to `tol`.
void ExpectNonTrivialMultipliers(const FloquetResult& f,
                                 const std::vector<std::complex<double>>& expected, double tol) {
  std::vector<std::complex<double>> got;
  for (const auto& m : f.multipliers) {
    if (m.kind == MultiplierKind::kNonTrivial) got.push_back(m.value);
  }
  got = Sorted(got);
  ASSERT_EQ(got.size(), expected.size());
  for (size_t k = 0; k < got.size(); ++k) {
    EXPECT_NEAR(got[k].real(), expected[k].real(), tol) << "multiplier " << k << ": " << got[k];
    EXPECT_NEAR(got[k].imag(), expected[k].imag(), tol) << "multiplier " << k << ": " << got[k];
  }
}

int CountKind(const FloquetResult& f, MultiplierKind kind) {
  int n = 0;
  for (const auto& m : f.multipliers) n += m.kind == kind;
  return n;
}

TEST(PassiveBipedCycle, FoundWithAllStatesFreeAndPeriodic) {
  const PassiveBiped model;
  const Vec p = model.DefaultParameters(), y0 = model.DefaultContinuousState();
  const CycleResult c = FindCycle(model, y0, Vec(0), p);  // section: all four free and periodic
  ASSERT_TRUE(c.converged()) << ToString(c.status) << ": " << c.message;
  EXPECT_EQ(c.unknown_names, (std::vector<std::string>{"gamma", "dgamma", "alpha", "dalpha"}));
  EXPECT_LE(c.residual, 1e-9);
  using namespace passive_biped;
  EXPECT_NEAR(c.state[kAlpha], -2 * c.state[kGamma], 1e-9);  // on the post-impact surface
  // The README's cycle at 1 degree (0.29103, -0.47589, -0.58205, 0.11329), stride time 2.0672, to
  // the accuracy of a fixed point of a stride map integrated at rtol 1e-10.
  EXPECT_NEAR(c.state[kGamma], 0.2910269404, 1e-8);
  EXPECT_NEAR(c.state[kDGamma], -0.4758940924, 1e-8);
  EXPECT_NEAR(c.state[kAlpha], -0.5820538809, 1e-8);
  EXPECT_NEAR(c.state[kDAlpha], 0.1132899711, 1e-8);
  EXPECT_NEAR(c.stride_time, 2.0672324631, 1e-8);
  // Independent check: one stride from the cycle state through the simulator returns to it.
  Simulator sim(model);
  const SimulationResult r = sim.Simulate(c.state, Vec(0), p, 1);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT((r.y_final - c.state).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_NEAR(r.t_final, c.stride_time, 1e-8);
  // Floquet: 4 multipliers. The post-impact states lie on the guard surface (the new swing foot
  // is on the ground) and, with all four states free, the stride map is constant along the flow:
  // one multiplier is 0, reported as trivial (flow_direction); the other three are the gait's.
  ASSERT_TRUE(c.floquet_computed);
  ASSERT_TRUE(c.floquet.ok()) << c.floquet.message;
  ASSERT_EQ(c.floquet.multipliers.size(), 4u);
  EXPECT_EQ(CountKind(c.floquet, MultiplierKind::kFlowDirection), 1);
  EXPECT_EQ(CountKind(c.floquet, MultiplierKind::kNonTrivial), 3);
  for (const auto& m : c.floquet.multipliers) {
    if (m.kind == MultiplierKind::kFlowDirection) {
      EXPECT_LT(m.abs(), 1e-6);
    }
  }
  // The README's multipliers 0.777 and -0.053 +/- 0.525i. Central differences and the exact
  // monodromy agree to about 1e-8, so 1e-6 is the accuracy the method gives.
  ExpectNonTrivialMultipliers(
      c.floquet, {{0.77687116, 0.0}, {-0.05343992, 0.52476204}, {-0.05343992, -0.52476204}}, 1e-6);
  EXPECT_NEAR(c.floquet.max_abs, 0.77687116, 1e-6);
  // The same gait multipliers from the exact (sensitivity) monodromy, and from the fixed-period
  // convention (whose trivial multiplier is the classical 1).
  {
    StrideMap map(model);
    FloquetOptions o;
    o.method = FloquetMethod::kExact;
    const FloquetResult exact = ComputeFloquet(map, c.state, Vec(0), p, o);
    o.flow_multiplier = FlowMultiplier::kFixedPeriod;
    const FloquetResult fixed = ComputeFloquet(map, c.state, Vec(0), p, o);
    ASSERT_TRUE(exact.ok()) << exact.message;
    ASSERT_TRUE(fixed.ok()) << fixed.message;
    const auto a = Sorted(c.floquet.NonTrivial()), b = Sorted(exact.NonTrivial()),
               d = Sorted(fixed.NonTrivial());
    ASSERT_EQ(b.size(), 3u);
    ASSERT_EQ(d.size(), 3u);
    for (size_t k = 0; k < 3; ++k) {
      EXPECT_LT(std::abs(a[k] - b[k]), 1e-6) << k;
      EXPECT_LT(std::abs(d[k] - b[k]), 1e-9) << k;
    }
    for (const FloquetResult* f : {&exact, &fixed}) {
      for (const auto& m : f->multipliers) {
        if (m.kind != MultiplierKind::kFlowDirection) continue;
        EXPECT_NEAR(m.value.real(), f == &exact ? 0.0 : 1.0, 1e-8);
      }
    }
  }
  // Cross-check of the gait's stability by simulation: from a perturbed cycle state the
  // post-impact states approach the cycle at the rate of the largest multiplier.
  Vec y_pert = c.state;
  y_pert[kDGamma] += 1e-4;
  const SimulationResult rp = sim.Simulate(y_pert, Vec(0), p, 12);
  ASSERT_TRUE(rp.ok()) << rp.message;
  const double d0 = (rp.events.y_plus(1) - c.state).norm(), d1 = (rp.y_final - c.state).norm();
  const double rate = std::pow(d1 / d0, 1.0 / 10);
  EXPECT_NEAR(rate, c.floquet.max_abs, 0.05);
  EXPECT_TRUE(c.floquet.stable);
  ::testing::Test::RecordProperty("max_abs", std::to_string(c.floquet.max_abs));
  std::cout << "passive_biped cycle: " << c.state.transpose() << ", stride time " << c.stride_time
            << ", multipliers:";
  for (const auto& m : c.floquet.multipliers) std::cout << " " << m.value << "(" << ToString(m.kind) << ")";
  std::cout << "\n";
}

TEST(CompassGaitCycle, FoundAndMatchesTheGaitTheSimulationSettlesOnto) {
  const CompassGait model;
  const Vec p = model.DefaultParameters(), y0 = model.DefaultContinuousState();
  Simulator sim(model);
  const SimulationResult settle = sim.Simulate(y0, Vec(0), p, 40);
  ASSERT_TRUE(settle.ok()) << settle.message;
  const Vec settled = settle.y_final;
  const CycleResult c = FindCycle(model, y0, Vec(0), p);
  ASSERT_TRUE(c.converged()) << ToString(c.status) << ": " << c.message;
  EXPECT_LT((c.state - settled).cwiseAbs().maxCoeff(), 1e-6);
  ASSERT_TRUE(c.floquet.ok()) << c.floquet.message;
  EXPECT_TRUE(c.floquet.stable);
  EXPECT_LT(c.floquet.max_abs, 1.0);
  using namespace compass_gait;
  EXPECT_NEAR(c.state[kThetaSw], -c.state[kThetaSt], 1e-9);
  // The README's stable cycle (-0.27128, 0.27128, 1.09287, 0.37614), with its stride time and
  // multipliers (fd and exact agree to about 1e-8).
  EXPECT_NEAR(c.state[0], -0.2712746177, 1e-8);
  EXPECT_NEAR(c.state[1], 0.2712746177, 1e-8);
  EXPECT_NEAR(c.state[2], 1.0928668102, 1e-8);
  EXPECT_NEAR(c.state[3], 0.3761345943, 1e-8);
  EXPECT_NEAR(c.stride_time, 0.7344606214, 1e-8);
  ExpectNonTrivialMultipliers(
      c.floquet, {{-0.20221610, 0.54341497}, {-0.20221610, -0.54341497}, {0.13138671, 0.0}}, 1e-6);
  std::cout << "compass_gait cycle: " << c.state.transpose() << ", stride time " << c.stride_time
            << ", multipliers:";
  for (const auto& m : c.floquet.multipliers) std::cout << " " << m.value << "(" << ToString(m.kind) << ")";
  std::cout << "\n";
}

}  // namespace
}  // namespace hybridgait
