// Cost of the passive biped's right-hand side built with the multibody layer (automatic
// differentiation of the kinematics with the Taylor2 scalar) against a hand-derived right-hand
// side of the same model written here from the closed form of the spec (passive_biped.md section
// 5); and of one passive-biped stride through hybridgait::Simulator.
#include <cmath>

#include <benchmark/benchmark.h>

#include "hybridgait/sim/simulator.h"
#include "passive_biped/passive_biped.h"

namespace {

using hybridgait::PassiveBiped;
namespace pb = hybridgait::passive_biped;

// Spec section 5, closed form: M and h written out, then M^-1 h by Cramer's rule.
void HandFlow(const double* y, const double* p, double* dydt) {
  const double gm = y[0], dg = y[1], al = y[2], da = y[3];
  const double gx = std::sin(p[pb::kSlope]), gy = -std::cos(p[pb::kSlope]);
  const double r = p[pb::kRFoot], rho = p[pb::kL0] - r, m1 = p[pb::kM1], m2 = p[pb::kM2],
               lx = p[pb::kL2x], ly = p[pb::kL2y], j2 = p[pb::kJ2];
  const double IL = j2 + m2 * (lx * lx + ly * ly), mt = m1 + 2 * m2;
  const double sg = std::sin(gm), cg = std::cos(gm), st = std::sin(gm + al),
               ct = std::cos(gm + al), sa = std::sin(al), ca = std::cos(al);
  const double wx = -(r + rho * cg), wy = -rho * sg;
  // d'(theta) = lx n(theta) - ly e(theta), n = (cos, sin), e = (sin, -cos)
  const double d1x = lx * cg - ly * sg, d1y = lx * sg + ly * cg;
  const double d2x = lx * ct - ly * st, d2y = lx * st + ly * ct;
  const double w2 = r * r + 2 * r * rho * cg + rho * rho;
  const double wd1 = -r * (lx * cg - ly * sg) - rho * lx;  // theta = gamma: cos(0) = 1, sin(0) = 0
  const double wd2 = -r * (lx * ct - ly * st) - rho * (lx * ca - ly * sa);
  const double M00 = mt * w2 + 2 * m2 * (wd1 + wd2) + 2 * IL;
  const double M01 = m2 * wd2 + IL;
  const double M11 = IL;
  const double s_g = lx * sg + ly * cg, s_t = lx * st + ly * ct, s_a = lx * sa + ly * ca;
  const double h0 = mt * (gx * wx + gy * wy) + m2 * (gx * (d1x + d2x) + gy * (d1y + d2y)) +
                    mt * r * rho * sg * dg * dg - m2 * r * (s_g + s_t) * dg * dg -
                    m2 * (rho * s_a + r * s_t) * (da * da + 2 * dg * da);
  const double h1 = m2 * (gx * d2x + gy * d2y) + m2 * rho * s_a * dg * dg;
  const double det = M00 * M11 - M01 * M01;
  dydt[0] = dg;
  dydt[1] = (M11 * h0 - M01 * h1) / det;
  dydt[2] = da;
  dydt[3] = (M00 * h1 - M01 * h0) / det;
}

// States visited along a stride, so that neither variant runs on one cached input.
struct States {
  static constexpr int kCount = 64;
  double y[kCount][4];
  States() {
    for (int k = 0; k < kCount; ++k) {
      const double s = static_cast<double>(k) / kCount;
      y[k][0] = 0.3 - 0.6 * s;
      y[k][1] = -0.5 - 0.2 * s;
      y[k][2] = -0.6 + 1.2 * s;
      y[k][3] = 0.5 + 0.4 * s;
    }
  }
};

void BM_PassiveBipedRhsLayer(benchmark::State& state) {
  const PassiveBiped model;
  const Eigen::VectorXd p = model.DefaultParameters();
  const States s;
  double out[4];
  int k = 0;
  for (auto _ : state) {
    model.FlowMap(0, s.y[k], nullptr, p.data(), out);
    benchmark::DoNotOptimize(out);
    k = (k + 1) % States::kCount;
  }
}
BENCHMARK(BM_PassiveBipedRhsLayer);

void BM_PassiveBipedRhsHand(benchmark::State& state) {
  const PassiveBiped model;
  const Eigen::VectorXd p = model.DefaultParameters();
  const States s;
  double out[4], check[4];
  // The two right-hand sides agree (else the comparison would mean nothing).
  for (int i = 0; i < States::kCount; ++i) {
    HandFlow(s.y[i], p.data(), out);
    model.FlowMap(0, s.y[i], nullptr, p.data(), check);
    for (int j = 0; j < 4; ++j) {
      if (std::fabs(out[j] - check[j]) > 1e-13) state.SkipWithError("hand RHS disagrees");
    }
  }
  int k = 0;
  for (auto _ : state) {
    HandFlow(s.y[k], p.data(), out);
    benchmark::DoNotOptimize(out);
    k = (k + 1) % States::kCount;
  }
}
BENCHMARK(BM_PassiveBipedRhsHand);

// Exact 4 x 4 flow Jacobian through the layer (T = ceres::Jet<double, 4>).
void BM_PassiveBipedFlowJacobianLayer(benchmark::State& state) {
  const PassiveBiped model;
  const Eigen::VectorXd p = model.DefaultParameters();
  const States s;
  double out[4], jac[16];
  int k = 0;
  for (auto _ : state) {
    model.FlowJacobian(0, s.y[k], nullptr, p.data(), out, jac);
    benchmark::DoNotOptimize(jac);
    k = (k + 1) % States::kCount;
  }
}
BENCHMARK(BM_PassiveBipedFlowJacobianLayer);

void BM_PassiveBipedJumpMapLayer(benchmark::State& state) {
  const PassiveBiped model;
  const Eigen::VectorXd p = model.DefaultParameters();
  const States s;
  double out[4];
  int k = 0;
  for (auto _ : state) {
    model.JumpMap(0, 0, s.y[k], nullptr, p.data(), out, nullptr);
    benchmark::DoNotOptimize(out);
    k = (k + 1) % States::kCount;
  }
}
BENCHMARK(BM_PassiveBipedJumpMapLayer);

// One stride from the default state to touchdown (rtol 1e-10, atol 1e-12).
void BM_PassiveBipedStride(benchmark::State& state) {
  const PassiveBiped model;
  hybridgait::SimulatorOptions options;
  options.method = static_cast<hybridgait::IntegratorMethod>(state.range(0));
  state.SetLabel(hybridgait::ToString(options.method));
  hybridgait::Simulator sim(model, options);
  const Eigen::VectorXd y0 = model.DefaultContinuousState(), p = model.DefaultParameters();
  const Eigen::VectorXd z0(0);
  hybridgait::SimulationResult r;
  for (auto _ : state) {
    sim.Simulate(y0, z0, p, 1, &r);
    benchmark::DoNotOptimize(r.y_final.data());
  }
  if (!r.ok()) state.SkipWithError(r.message.c_str());
  state.counters["steps"] = static_cast<double>(r.counters.steps);
  state.counters["rhs"] = static_cast<double>(r.counters.rhs_evals);
}
BENCHMARK(BM_PassiveBipedStride)
    ->Arg(static_cast<int>(hybridgait::IntegratorMethod::kAdams))
    ->Arg(static_cast<int>(hybridgait::IntegratorMethod::kDopri5))
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
