// actuated_biped: the passive biped with a Fourier-excited hip torque on level ground. Checked
// against the passive biped it extends (no excitation: the same model), against closed forms of
// the torque's effect (M ddq differs by (0, T); dE/dt = T dalpha), by an energy ledger over a
// stride, and through the stride map and cycle search: a periodic level-ground gait with Floquet
// multipliers by finite differences and exactly, the two-stride map, COT against the tolerance.
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "../support/ledger_model.h"
#include "../support/tolerance.h"
#include "actuated_biped/actuated_biped.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/poincare/stride_map.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait {
namespace actuated_biped_test {

using namespace actuated_biped;
using Vec = Eigen::VectorXd;

// The hip torque written out from the excitation's definition, term by term with std::sin/cos
// (the model evaluates the harmonics by a recurrence).
double TorqueByDefinition(const ActuatedBiped& m, double tau, const double* p) {
  const Layout& l = m.parameters();
  const double phi = 2 * M_PI * p[l.IndexOf("strideFreq")] * tau;
  double T = p[l.IndexOf("hip_offset")];
  for (int k = 1; k <= kHarmonics; ++k) {
    T += p[l.IndexOf("sinhip_" + std::to_string(k))] * std::sin(k * phi) +
         p[l.IndexOf("coship_" + std::to_string(k))] * std::cos(k * phi);
  }
  return T;
}

// Parameters with every harmonic in use, so that the checks see all of them.
Vec RichParameters(const ActuatedBiped& m) {
  Vec p = m.DefaultParameters();
  const Layout& l = m.parameters();
  p[l.IndexOf("sinhip_1")] = 0.004;
  p[l.IndexOf("sinhip_2")] = -0.003;
  p[l.IndexOf("sinhip_3")] = 0.002;
  p[l.IndexOf("coship_2")] = 0.001;
  p[l.IndexOf("coship_3")] = -0.0015;
  return p;
}

TEST(ActuatedBiped, LayoutExtendsThePassiveBiped) {
  const ActuatedBiped m;
  const PassiveBiped passive;
  ASSERT_EQ(m.ny(), 6);
  ASSERT_EQ(m.np(), passive.np() + 2 + 2 * kHarmonics);
  for (int i = 0; i < passive.ny(); ++i) {
    EXPECT_EQ(m.continuous_states()[i].name, passive.continuous_states()[i].name);
  }
  for (int i = 0; i < passive.np(); ++i) {
    EXPECT_EQ(m.parameters()[i].name, passive.parameters()[i].name);
  }
  EXPECT_EQ(m.DefaultParameters()[passive_biped::kSlope], 0.0);  // level ground
  EXPECT_EQ(m.parameters()[kStrideFreq].name, "strideFreq");
  EXPECT_EQ(m.section().fixed, (std::vector<std::string>{"time", "posWork"}));
}

TEST(ActuatedBiped, TheTorqueActsBetweenTheLegs) {
  const ActuatedBiped m;
  const PassiveBiped passive;
  const Vec p = RichParameters(m);
  for (const auto& s : std::vector<std::array<double, 5>>{{0.3, -0.46, -0.6, 0.16, 0.0},
                                                          {0.1, -0.5, 0.2, 0.3, 0.37},
                                                          {-0.25, -0.4, 0.5, -0.1, 1.9}}) {
    const double y[6] = {s[0], s[1], s[2], s[3], s[4], 0.0};
    const double T = TorqueByDefinition(m, y[kTime], p.data());
    EXPECT_NEAR(m.HipTorque(y[kTime], p.data()), T, 1e-15);
    double f[6], f_passive[4];
    m.FlowMap(0, y, nullptr, p.data(), f);
    passive.FlowMap(0, y, nullptr, p.data(), f_passive);
    // M (ddq - ddq_passive) = (0, T): the torque's generalized force is T on alpha only.
    const double q[2] = {y[kGamma], y[kAlpha]}, dq[2] = {y[kDGamma], y[kDAlpha]};
    PassiveBiped::Stance::MatrixQ<double> M;
    PassiveBiped::Stance::VectorQ<double> h;
    passive.stance().Dynamics(q, dq, p.data(), &M, &h);
    const Eigen::Vector2d diff(f[kDGamma] - f_passive[kDGamma], f[kDAlpha] - f_passive[kDAlpha]);
    const Eigen::Vector2d force = M * diff;
    EXPECT_NEAR(force[0], 0.0, 1e-15);
    EXPECT_NEAR(force[1], T, 1e-15);
    EXPECT_EQ(f[kGamma], y[kDGamma]);
    EXPECT_EQ(f[kAlpha], y[kDAlpha]);
    EXPECT_EQ(f[kTime], 1.0);
    EXPECT_NEAR(f[kPosWork], std::max(0.0, T * y[kDAlpha]), 1e-16);
    // Power balance: dE/dt along the flow is the actuator power T dalpha (central differences
    // of the energy along the flow direction, step 1e-5: error ~1e-10).
    const double hstep = 1e-5;
    double yp[6], ym[6];
    for (int i = 0; i < 6; ++i) {
      yp[i] = y[i] + hstep * f[i];
      ym[i] = y[i] - hstep * f[i];
    }
    const double dEdt = (*m.MechanicalEnergy(yp, nullptr, p.data()) -
                         *m.MechanicalEnergy(ym, nullptr, p.data())) /
                        (2 * hstep);
    EXPECT_NEAR(dEdt, T * y[kDAlpha], 1e-9);
  }
}

TEST(ActuatedBiped, WithoutExcitationItIsThePassiveBiped) {
  // All excitation coefficients zero and the passive biped's slope: the same limit cycle and
  // multipliers as passive_biped, no work, COT 0.
  const ActuatedBiped m;
  const PassiveBiped passive;
  Vec p = Vec::Zero(m.np());
  p.head(passive.np()) = passive.DefaultParameters();
  p[kStrideFreq] = 0.5;
  Vec y0 = Vec::Zero(6);
  y0.head(4) = passive.DefaultContinuousState();
  CycleOptions o;
  o.stride_map.simulator = Tolerance(1e-12);
  o.jacobian = CycleJacobian::kExact;
  o.floquet.method = FloquetMethod::kExact;
  const CycleResult a = FindCycle(m, y0, Vec(0), p, o);
  const CycleResult b = FindCycle(passive, passive.DefaultContinuousState(), Vec(0),
                                  passive.DefaultParameters(), o);
  ASSERT_TRUE(a.converged() && b.converged()) << a.message << " / " << b.message;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(a.state[i], b.state[i], 1e-10) << i;
  EXPECT_NEAR(a.stride_time, b.stride_time, 1e-10);
  EXPECT_EQ(a.state[kPosWork], 0.0);
  EXPECT_EQ(a.outputs[m.OutputIndex("positive_work")], 0.0);
  EXPECT_EQ(a.outputs[m.OutputIndex("COT")], 0.0);
  EXPECT_NEAR(a.outputs[m.OutputIndex("step_length")],
              b.outputs[passive.OutputIndex("step_length")], 1e-10);
  ASSERT_TRUE(a.floquet.ok() && b.floquet.ok());
  const auto mu_a = a.floquet.NonTrivial(), mu_b = b.floquet.NonTrivial();
  // The passive biped's fourth multiplier (~0: the post-impact states lie on alpha = -2 gamma)
  // counts as along the flow, where the section keeps the flow direction; the actuated biped's
  // section leaves out the clock, so there it is a (zero) multiplier of the gait.
  ASSERT_EQ(mu_a.size(), 4u);
  ASSERT_EQ(mu_b.size(), 3u);
  for (size_t k = 0; k < 3; ++k) EXPECT_LT(std::abs(mu_a[k] - mu_b[k]), 1e-8) << k;
  EXPECT_LT(std::abs(mu_a[3]), 1e-12);
}

TEST(ActuatedBiped, EnergyBalancesOverAStride) {
  // A ledger state integrates the signed power T dalpha: over the stride the energy gained on
  // the flow is that work, and the touchdown loses it again on the periodic gait.
  const ActuatedBiped m;
  const LedgerModel ledger(m, {"work"},
                           [&m](double, const double* y, const double*, const double* p,
                                double* r) { r[0] = m.HipTorque(y[kTime], p) * y[kDAlpha]; });
  const Vec p = RichParameters(m);
  Vec y0 = Vec::Zero(7);
  y0.head(6) = m.DefaultContinuousState();
  Simulator sim(ledger, Tolerance(1e-12));
  const SimulationResult r = sim.Simulate(y0, Vec(0), p, 1);
  ASSERT_TRUE(r.ok()) << r.message;
  const int last = r.events.size() - 1;
  ASSERT_EQ(r.events[last].event, kTouchdown);
  const Vec ym = r.events.y_minus(last), yp = r.events.y_plus(last);
  auto energy = [&](const Vec& y) { return *m.MechanicalEnergy(y.data(), nullptr, p.data()); };
  const double work = ym[6];
  std::printf("flow: energy change %.12f, signed work %.12f, positive work %.12f; impact %.12f\n",
              energy(ym) - energy(y0), work, ym[kPosWork], energy(yp) - energy(ym));
  EXPECT_NEAR(energy(ym) - energy(y0), work, 1e-9);
  EXPECT_GE(ym[kPosWork], work);
  EXPECT_LT(energy(yp) - energy(ym), 0);  // plastic impact
  EXPECT_EQ(yp[kTime], 0.0);               // the clock restarts
  EXPECT_EQ(yp[kPosWork], ym[kPosWork]);
}

TEST(ActuatedBiped, PeriodicLevelGroundGaitWithFloquetMultipliersFdAndExact) {
  const ActuatedBiped m;
  const Vec y0 = m.DefaultContinuousState(), p = m.DefaultParameters();
  CycleOptions fd, exact;
  exact.jacobian = CycleJacobian::kExact;
  exact.floquet.method = FloquetMethod::kExact;
  const CycleResult a = FindCycle(m, y0, Vec(0), p, fd);
  const CycleResult b = FindCycle(m, y0, Vec(0), p, exact);
  ASSERT_TRUE(a.converged() && b.converged()) << a.message << " / " << b.message;
  EXPECT_LE(b.residual, 1e-10);
  EXPECT_EQ(b.unknowns.size(), 4);  // the clock and the work are not section coordinates
  // The README's values (rtol 1e-10).
  EXPECT_NEAR(b.outputs[m.OutputIndex("COT")], 0.0196533, 1e-6);
  EXPECT_NEAR(b.outputs[m.OutputIndex("speed")], 0.270031, 1e-6);
  EXPECT_NEAR(b.stride_time, 2.207835, 1e-6);
  ASSERT_TRUE(a.floquet.ok() && b.floquet.ok());
  EXPECT_TRUE(b.floquet.stable);
  EXPECT_NEAR(b.floquet.max_abs, 0.736803, 1e-6);
  const auto mu_fd = a.floquet.NonTrivial(), mu_exact = b.floquet.NonTrivial();
  ASSERT_EQ(mu_fd.size(), 4u);  // the fourth ~0 (alpha = -2 gamma after every touchdown)
  ASSERT_EQ(mu_exact.size(), 4u);
  for (size_t k = 0; k < 4; ++k) EXPECT_LT(std::abs(mu_fd[k] - mu_exact[k]), 1e-7) << k;
  EXPECT_LT(std::abs(mu_exact[3]), 1e-12);
  // Independently: one simulated stride from the cycle returns to it.
  Simulator sim(m);
  const SimulationResult r = sim.Simulate(b.state, Vec(0), b.parameters, 1);
  ASSERT_TRUE(r.ok()) << r.message;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.y_final[i], b.state[i], 1e-9) << i;
}

TEST(ActuatedBiped, TwoStrideMapIsTheOneStrideMapTwice) {
  const ActuatedBiped m;
  const Vec y0 = m.DefaultContinuousState(), p = RichParameters(m);
  StrideMapOptions two_strides;
  two_strides.strides = 2;
  StrideMap one(m), two(m, two_strides);
  const StrideResult a = one.Apply(y0, Vec(0), p);
  ASSERT_TRUE(a.ok()) << a.message;
  const StrideResult b = one.Apply(a.y_end, a.z_end, p);
  const StrideResult ab = two.Apply(y0, Vec(0), p);
  ASSERT_TRUE(b.ok() && ab.ok());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(ab.y_end[i], b.y_end[i], 1e-9) << i;
  EXPECT_EQ(ab.y_end[kTime], 0.0);
  const int L = m.OutputIndex("step_length"), W = m.OutputIndex("positive_work"),
            D = m.OutputIndex("weight_distance"), cot = m.OutputIndex("COT");
  EXPECT_NEAR(ab.outputs[0], a.outputs[0] + b.outputs[0], 1e-9);
  EXPECT_NEAR(ab.outputs[L], a.outputs[L] + b.outputs[L], 1e-9);
  EXPECT_NEAR(ab.outputs[W], a.outputs[W] + b.outputs[W], 1e-9);
  EXPECT_NEAR(ab.outputs[cot], ab.outputs[W] / ab.outputs[D], 1e-15);
  EXPECT_NEAR(a.outputs[D], (p[passive_biped::kM1] + 2 * p[passive_biped::kM2]) * a.outputs[L],
              1e-15);
}

TEST(ActuatedBiped, CostOfTransportConvergesWithTheTolerance) {
  const ActuatedBiped stop;
  ActuatedBipedOptions no_stops;
  no_stops.stop_at_power_kinks = false;
  const ActuatedBiped through(no_stops);
  const Vec y0 = stop.DefaultContinuousState(), p = RichParameters(stop);
  const int cot = stop.OutputIndex("COT");
  for (IntegratorMethod method : {IntegratorMethod::kAdams, IntegratorMethod::kDopri5}) {
    auto stride_cot = [&](const ActuatedBiped& m, double rtol) {
      StrideMapOptions o;
      o.simulator = Tolerance(rtol);
      o.simulator.method = method;
      StrideMap map(m, o);
      const StrideResult r = map.Apply(y0, Vec(0), p);
      EXPECT_TRUE(r.ok()) << r.message;
      return r.outputs[cot];
    };
    const double ref = stride_cot(stop, 1e-13);
    std::printf("%s: COT of a stride (reference %.15f at rtol 1e-13)\n  rtol    stopping at "
                "kinks   integrating through them\n",
                ToString(method), ref);
    for (double rtol : {1e-6, 1e-8, 1e-10, 1e-12}) {
      const double e_stop = std::abs(stride_cot(stop, rtol) - ref);
      std::printf("  %.0e   %.2e            %.2e\n", rtol, e_stop,
                  std::abs(stride_cot(through, rtol) - ref));
      EXPECT_LT(e_stop, 100 * rtol + 1e-12) << ToString(method) << " rtol " << rtol;
    }
  }
}

}  // namespace actuated_biped_test
}  // namespace hybridgait
