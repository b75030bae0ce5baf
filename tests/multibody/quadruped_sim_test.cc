// bounding_quadruped through the simulator, the stride map and the cycles layer: the event sequence
// of the default stride, energy bookkeeping over a stride, convergence of the cost of transport
// with the tolerance, constraint drift, the two-stride map, and a periodic bounding gait with its
// Floquet multipliers (finite differences against exact sensitivities).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bounding_quadruped/bounding_quadruped.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/poincare/stride_map.h"
#include "hybridgait/sim/simulator.h"
#include "../support/ledger_model.h"
#include "../support/tolerance.h"

namespace hybridgait {
namespace quadruped_sim_test {

using namespace bounding_quadruped;
using Vec = Eigen::VectorXd;

// The names of the contact events (touchdowns and lift-offs) of a simulation, in order.
std::vector<std::string> ContactEvents(const HybridModel& m, const SimulationResult& r) {
  std::vector<std::string> names;
  for (int k = 0; k < r.events.size(); ++k) {
    const int e = r.events[k].event;
    if (e <= kBackLiftoff) names.push_back(m.events()[static_cast<size_t>(e)].name);
  }
  return names;
}

TEST(QuadrupedStride, EventSequenceIsPhysicalAndIndependentOfTheTolerance) {
  const BoundingQuadruped m;
  const Vec y0 = m.DefaultContinuousState(), z0 = m.DefaultDiscreteState(), p = m.DefaultParameters();
  Simulator ref_sim(m, Tolerance(1e-12));
  const SimulationResult ref = ref_sim.Simulate(y0, z0, p, 1);
  ASSERT_TRUE(ref.ok()) << ref.message;
  const std::vector<std::string> expected = {"back_touchdown", "front_touchdown", "back_liftoff",
                                             "front_liftoff"};
  EXPECT_EQ(ContactEvents(m, ref), expected);
  EXPECT_NEAR(ref.t_final, 1 / p[kStrideFreq], 1e-12);
  EXPECT_EQ(ref.counters.armed_past, 0);
  // The double-contact impact (front touchdown with the back foot down) keeps the back foot: its
  // impulse pushes, so complementarity agrees with Remy's map on this stride.
  for (int k = 0; k < ref.events.size(); ++k) {
    if (ref.events[k].event == kFrontTouchdown) {
      EXPECT_EQ(ref.events.z_minus(k)[kPhaseB], kStance);
      EXPECT_EQ(ref.events.z_plus(k)[kPhaseB], kStance);
    }
  }
  for (double rtol : {1e-6, 1e-8, 1e-10}) {
    Simulator sim(m, Tolerance(rtol));
    const SimulationResult r = sim.Simulate(y0, z0, p, 1);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(ContactEvents(m, r), expected) << "rtol " << rtol;
    // Each contact event at the same time as with the tight tolerance, to what rtol allows.
    int kr = 0;
    for (int k = 0; k < r.events.size(); ++k) {
      if (r.events[k].event > kBackLiftoff) continue;
      while (ref.events[kr].event > kBackLiftoff) ++kr;
      EXPECT_NEAR(r.events[k].time, ref.events[kr].time, 1e3 * rtol) << "rtol " << rtol;
      ++kr;
    }
  }
}

TEST(QuadrupedStride, CostOfTransportConvergesWithTheTolerance) {
  const BoundingQuadruped stop;
  BoundingQuadrupedOptions no_stops;
  no_stops.stop_at_power_kinks = false;
  const BoundingQuadruped through(no_stops);
  const Vec y0 = stop.DefaultContinuousState(), z0 = stop.DefaultDiscreteState(),
            p = stop.DefaultParameters();
  for (IntegratorMethod method : {IntegratorMethod::kAdams, IntegratorMethod::kDopri5}) {
    auto cot = [&](const BoundingQuadruped& m, double rtol) {
      SimulatorOptions o = Tolerance(rtol);
      o.method = method;
      Simulator sim(m, o);
      const SimulationResult r = sim.Simulate(y0, z0, p, 1);
      EXPECT_TRUE(r.ok()) << r.message;
      return r.z_final[kCOT];
    };
    const double ref = cot(stop, 1e-13);
    std::printf("%s: COT of the default stride against rtol (reference %.15f at 1e-13):\n",
                ToString(method), ref);
    std::printf("  rtol     stopping at kinks   integrating through them\n");
    std::vector<double> err_stop, err_through;
    for (double rtol : {1e-6, 1e-8, 1e-10, 1e-12}) {
      err_stop.push_back(std::abs(cot(stop, rtol) - ref));
      err_through.push_back(std::abs(cot(through, rtol) - ref));
      std::printf("  %.0e    %.2e            %.2e\n", rtol, err_stop.back(), err_through.back());
    }
    // Converges with the tolerance (measured: error / rtol between 5 and 70 on both integrators).
    const double rtols[] = {1e-6, 1e-8, 1e-10, 1e-12};
    for (size_t i = 0; i < err_stop.size(); ++i) {
      EXPECT_LT(err_stop[i], 200 * rtols[i] + 1e-11) << ToString(method) << " rtol " << rtols[i];
    }
  }
  // Smooth in the excitation: central differences of COT in sinalphaF_1 with steps 1e-3 .. 1e-6
  // at rtol 1e-11 agree as O(h^2) plus the integration noise / h.
  const int s1 = stop.parameters().IndexOf("sinalphaF_1");
  auto slope = [&](const BoundingQuadruped& m, double h) {
    Simulator sim(m, Tolerance(1e-11));
    Vec pp = p, pm = p;
    pp[s1] += h;
    pm[s1] -= h;
    const double a = sim.Simulate(y0, z0, pp, 1).z_final[kCOT];
    const double b = sim.Simulate(y0, z0, pm, 1).z_final[kCOT];
    return (a - b) / (2 * h);
  };
  std::printf("dCOT/d sinalphaF_1 by central differences (rtol 1e-11):\n  h      stopping at kinks   "
              "integrating through them\n");
  std::vector<double> d_stop;
  for (double h : {1e-3, 1e-4, 1e-5, 1e-6}) {
    d_stop.push_back(slope(stop, h));
    std::printf("  %.0e  %.12f      %.12f\n", h, d_stop.back(), slope(through, h));
  }
  // Measured: the estimates differ by 1.1e-5 (h 1e-4 vs 1e-5) and 1.8e-4 (1e-5 vs 1e-6) when
  // stopping at the kinks, 5.5e-5 and 9e-4 when integrating through them.
  EXPECT_NEAR(d_stop[1], d_stop[2], 3e-5);
  EXPECT_NEAR(d_stop[2], d_stop[3], 4e-4);
}

// The quadruped with two ledger states that integrate the signed actuator power sum F_i du_i and
// the damper dissipation sum b_i (du_i - dq_i)^2, for the energy balance.
LedgerModel EnergyLedger(const BoundingQuadruped& q) {
  return LedgerModel(q, {"work", "dissipation"},
                     [&q](double, const double* y, const double* z, const double* p, double* r) {
                       BoundingQuadruped::FlowTerms<double> f;
                       q.Terms(y, z, p, &f);
                       const double b[4] = {HipDamping(p), LegDamping(p), HipDamping(p),
                                            LegDamping(p)};
                       const int joint[4] = {3, 4, 5, 6};
                       r[0] = r[1] = 0;
                       for (int a = 0; a < 4; ++a) {
                         const double du = f.u[2 * a + 1], slip = du - f.dq[joint[a]];
                         r[0] += f.force[a] * du;
                         r[1] += b[a] * slip * slip;
                       }
                     });
}

TEST(QuadrupedStride, EnergyBalancesOverAStride) {
  const BoundingQuadruped q;
  const LedgerModel ledger = EnergyLedger(q);
  Vec y0 = Vec::Zero(18);
  y0.head(16) = q.DefaultContinuousState();
  const Vec z0 = q.DefaultDiscreteState(), p = q.DefaultParameters();
  Simulator sim(ledger, Tolerance(1e-12));
  const SimulationResult r = sim.Simulate(y0, z0, p, 1);
  ASSERT_TRUE(r.ok()) << r.message;
  auto energy = [&](const double* y) {
    const BoundingQuadruped::Energies e = q.EnergiesAt(y, p.data());
    return e.kinetic + e.gravity + e.spring;
  };
  double impacts = 0;
  int touchdowns = 0;
  for (int k = 0; k < r.events.size(); ++k) {
    const int e = r.events[k].event;
    if (e != kFrontTouchdown && e != kBackTouchdown) continue;
    ++touchdowns;
    const double loss = energy(r.events.y_plus(k).data()) - energy(r.events.y_minus(k).data());
    EXPECT_LT(loss, 0) << "a plastic impact loses energy";
    impacts += loss;
  }
  EXPECT_EQ(touchdowns, 2);
  const int last = r.events.size() - 1;
  const double* end = r.events.y_minus(last).data();  // before the clock reset
  const double change = energy(end) - energy(y0.data());
  const double work = end[16], dissipation = end[17];
  std::printf("energy over the default stride: change %.12f = work %.12f - dissipation %.12f + "
              "impacts %.12f (residual %.2e); positive work %.12f\n",
              change, work, dissipation, impacts, change - (work - dissipation + impacts),
              end[kPosWork]);
  EXPECT_NEAR(change, work - dissipation + impacts, 1e-8);
  EXPECT_GT(dissipation, 0);
  EXPECT_GE(end[kPosWork], work);  // positive part of the power, never recovered
}

TEST(QuadrupedStride, StanceFeetDoNotDrift) {
  // Contacts are held at the acceleration level; their position drift over a stance phase is the
  // integration error. Measured at every lift-off: the lifting foot's height and velocity.
  const BoundingQuadruped m;
  const Vec y0 = m.DefaultContinuousState(), z0 = m.DefaultDiscreteState(), p = m.DefaultParameters();
  for (double rtol : {1e-8, 1e-10, 1e-12}) {
    Simulator sim(m, Tolerance(rtol));
    const SimulationResult r = sim.Simulate(y0, z0, p, 3);
    ASSERT_TRUE(r.ok()) << r.message;
    double worst_height = 0, worst_speed = 0;
    for (int k = 0; k < r.events.size(); ++k) {
      const int e = r.events[k].event;
      if (e != kFrontLiftoff && e != kBackLiftoff) continue;
      const int c = e == kFrontLiftoff ? kFront : kBack;
      std::array<double, 7> q, dq;
      for (int i = 0; i < 7; ++i) {
        q[i] = r.events.y_minus(k)[kQ[i]];
        dq[i] = r.events.y_minus(k)[kDQ[i]];
      }
      BoundingQuadruped::Body::ContactKinematics<double> ck;
      m.body().Contacts(q.data(), dq.data(), p.data(), &ck);
      const Eigen::Vector2d v = ck.jacobian[c] * Eigen::Map<const Eigen::Matrix<double, 7, 1>>(dq.data());
      worst_height = std::max(worst_height, std::abs(ck.position[c][1]));
      worst_speed = std::max(worst_speed, v.cwiseAbs().maxCoeff());
    }
    std::printf("rtol %.0e: stance-foot drift at lift-off: height %.2e, speed %.2e\n", rtol,
                worst_height, worst_speed);
    EXPECT_LT(worst_height, 100 * rtol);
    EXPECT_LT(worst_speed, 100 * rtol);
  }
}

TEST(QuadrupedStrideMap, TwoStrideMapIsTheOneStrideMapTwice) {
  const BoundingQuadruped m;
  const Vec y0 = m.DefaultContinuousState(), z0 = m.DefaultDiscreteState(), p = m.DefaultParameters();
  StrideMap one(m), two(m, [] {
    StrideMapOptions o;
    o.strides = 2;
    return o;
  }());
  const StrideResult a = one.Apply(y0, z0, p);
  ASSERT_TRUE(a.ok()) << a.message;
  const StrideResult b = one.Apply(a.y_end, a.z_end, p);
  const StrideResult ab = two.Apply(y0, z0, p);
  ASSERT_TRUE(b.ok() && ab.ok());
  for (int i : one.section_states()) EXPECT_NEAR(ab.y_end[i], b.y_end[i], 1e-9) << i;
  EXPECT_NEAR(ab.y_end[kTime], b.y_end[kTime], 1e-12);  // the excitation phase is consistent
  // Outputs: sums over the strides, ratios of the sums.
  const int L = m.OutputIndex("step_length"), W = m.OutputIndex("positive_work"),
            cot = m.OutputIndex("COT");
  EXPECT_NEAR(ab.outputs[L], a.outputs[L] + b.outputs[L], 1e-9);
  EXPECT_NEAR(ab.outputs[W], a.outputs[W] + b.outputs[W], 1e-9);
  EXPECT_NEAR(ab.outputs[cot], ab.outputs[W] / ab.outputs[L], 1e-15);
  EXPECT_NEAR(ab.outputs[0], 4.0, 1e-12);
  // The model's own COT (set by the stride end from x and posWork) is the output of one stride
  // started at x = 0 without work.
  EXPECT_NEAR(a.z_end[kCOT], a.outputs[cot], 1e-12);
}

TEST(QuadrupedCycle, PeriodicBoundingGaitWithFloquetMultipliersFdAndExact) {
  const BoundingQuadruped m;
  const Vec y0 = m.DefaultContinuousState(), z0 = m.DefaultDiscreteState(), p = m.DefaultParameters();
  CycleOptions o;
  o.jacobian = CycleJacobian::kExact;
  const CycleResult c = FindCycle(m, y0, z0, p, o);
  ASSERT_TRUE(c.converged()) << c.message;
  EXPECT_EQ(c.unknowns.size(), 13);
  EXPECT_LE(c.residual, 1e-10);
  // Independently: one stride through the simulator from the cycle returns to it.
  Simulator sim(m);
  const SimulationResult r = sim.Simulate(c.state, z0, p, 1);
  ASSERT_TRUE(r.ok());
  StrideMap map(m);
  for (int i : map.section_states()) EXPECT_NEAR(r.y_final[i], c.state[i], 1e-9) << i;
  EXPECT_NEAR(c.outputs[m.OutputIndex("COT")], r.z_final[kCOT], 1e-9);
  ASSERT_TRUE(c.floquet_computed && c.floquet.ok()) << c.floquet.message;
  EXPECT_EQ(c.floquet.multipliers.size(), 13u);  // x, time and posWork are fixed: no multiplier
  FloquetOptions exact;
  exact.method = FloquetMethod::kExact;
  const FloquetResult fe = ComputeFloquet(map, c.state, z0, p, exact);
  ASSERT_TRUE(fe.ok()) << fe.message;
  EXPECT_LT((fe.monodromy - c.floquet.monodromy).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(fe.max_abs, c.floquet.max_abs, 1e-6);
  std::printf("bounding gait: COT %.10f, speed %.10f, max |mu| fd %.10f exact %.10f\n",
              c.outputs[m.OutputIndex("COT")], c.outputs[m.OutputIndex("speed")],
              c.floquet.max_abs, fe.max_abs);
}

}  // namespace quadruped_sim_test
}  // namespace hybridgait
