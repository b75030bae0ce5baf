// The SLIP runner (models/files/slip_runner.toml; Seyfarth et al. 2002), a model that exists only
// as a file, against an independent reference written here: the apex-to-apex map with closed-form
// ballistic flights and the stance phase integrated by classical RK4 in the foot's frame (lift-off
// located by bisection on the last step). Checks: the periodic apex height, stride time and step
// length of the cycle; the Floquet multiplier against central differences of the reference map;
// energy conservation at every event of a stride; stability inside the self-stable interval of
// the angle of attack and instability outside it; its period doubling as the branch point of the
// two-stride map.
#include <cmath>
#include <complex>
#include <string>

#include <gtest/gtest.h>

#include "builtin_models.h"
#include "hybridgait/continuation/branch_switching.h"
#include "hybridgait/continuation/continuation.h"
#include "hybridgait/continuation/limit_cycle_problem.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait {
namespace {

using Vec = Eigen::VectorXd;

std::string SlipPath() { return std::string(HYBRIDGAIT_SOURCE_DIR) + "/models/files/slip_runner.toml"; }

struct Params {
  double m = 80, L0 = 1, k = 20000, g = 9.81, alpha_deg = 68, E = 1784.8;
};

struct Apex {
  bool ok = false;
  double y = 0;       // next apex height
  double time = 0;    // apex to apex
  double length = 0;  // horizontal distance apex to apex
};

// Stance in the foot's frame, state (ux, uy, vx, vy): the spring pushes along the leg.
void StanceRate(const Params& p, const double* s, double* ds) {
  const double L = std::hypot(s[0], s[1]);
  const double f = p.k * (p.L0 - L) / (p.m * L);
  ds[0] = s[2];
  ds[1] = s[3];
  ds[2] = f * s[0];
  ds[3] = f * s[1] - p.g;
}
void Rk4(const Params& p, const double* s, double h, double* out) {
  double k1[4], k2[4], k3[4], k4[4], t[4];
  StanceRate(p, s, k1);
  for (int i = 0; i < 4; ++i) t[i] = s[i] + 0.5 * h * k1[i];
  StanceRate(p, t, k2);
  for (int i = 0; i < 4; ++i) t[i] = s[i] + 0.5 * h * k2[i];
  StanceRate(p, t, k3);
  for (int i = 0; i < 4; ++i) t[i] = s[i] + h * k3[i];
  StanceRate(p, t, k4);
  for (int i = 0; i < 4; ++i) out[i] = s[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

// The apex-to-apex map from apex height y0 (speed from the energy).
Apex NextApex(const Params& p, double y0) {
  Apex r;
  const double a = p.alpha_deg * M_PI / 180;
  const double vx0 = std::sqrt(2 * (p.E / p.m - p.g * y0));
  const double ytd = p.L0 * std::sin(a);
  if (!(y0 > ytd)) return r;
  const double t1 = std::sqrt(2 * (y0 - ytd) / p.g);  // falling flight
  double s[4] = {-p.L0 * std::cos(a), ytd, vx0, -p.g * t1};
  const double ux_td = s[0];
  const double dt = 1e-5;
  double t = 0;
  for (int step = 0; step < 1000000; ++step) {
    double n[4];
    Rk4(p, s, dt, n);
    if (std::hypot(n[0], n[1]) >= p.L0 && n[0] * n[2] + n[1] * n[3] > 0) {
      double lo = 0, hi = dt;  // lift-off inside this step
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        Rk4(p, s, mid, n);
        (std::hypot(n[0], n[1]) >= p.L0 ? hi : lo) = mid;
      }
      Rk4(p, s, hi, n);
      t += hi;
      for (int i = 0; i < 4; ++i) s[i] = n[i];
      if (!(s[3] > 0)) return r;  // no rising flight
      const double t3 = s[3] / p.g;
      r.ok = true;
      r.y = s[1] + s[3] * s[3] / (2 * p.g);
      r.time = t1 + t + t3;
      r.length = vx0 * t1 + (s[0] - ux_td) + s[2] * t3;
      return r;
    }
    for (int i = 0; i < 4; ++i) s[i] = n[i];
    t += dt;
    if (s[1] <= 0) return r;  // fell
  }
  return r;
}

class Slip : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = BuiltinModels().Create(SlipPath());
    alpha_ = model_->parameters().IndexOf("alpha0");
    y_ = model_->continuous_states().IndexOf("y");
  }
  CycleResult Cycle(double alpha_deg, double y_guess = 1.0) {
    Vec p = model_->DefaultParameters();
    p[alpha_] = alpha_deg;
    Vec y0 = model_->DefaultContinuousState();
    y0[y_] = y_guess;
    CycleOptions o;
    o.floquet.method = FloquetMethod::kExact;
    o.stride_map.simulator.rtol = 1e-11;
    o.stride_map.simulator.atol = 1e-12;
    return FindCycle(*model_, y0, model_->DefaultDiscreteState(), p, o);
  }
  static double Largest(const CycleResult& c) {
    double m = 0;
    for (const auto& x : c.floquet.multipliers) {
      if (x.kind == MultiplierKind::kNonTrivial) m = std::max(m, std::abs(x.value));
    }
    return m;
  }
  std::unique_ptr<HybridModel> model_;
  int alpha_ = -1, y_ = -1;
};

TEST_F(Slip, CycleMatchesTheHandIntegratedApexMap) {
  const CycleResult c = Cycle(68);
  ASSERT_TRUE(c.converged()) << c.message;
  Params p;
  const double y_star = c.state[y_];
  const Apex next = NextApex(p, y_star);
  ASSERT_TRUE(next.ok);
  EXPECT_NEAR(next.y, y_star, 1e-8);
  EXPECT_NEAR(next.time, c.stride_time, 1e-8);
  EXPECT_NEAR(next.length, c.outputs[model_->OutputIndex("step_length")], 1e-8);
  // The apex speed is the dependent coordinate: the energy fixes it.
  const int dx = model_->continuous_states().IndexOf("dx");
  EXPECT_NEAR(0.5 * p.m * c.state[dx] * c.state[dx] + p.m * p.g * y_star, p.E, 1e-9);
  // One non-trivial multiplier: d(next apex)/d(apex), against central differences of the
  // reference map.
  const double h = 1e-5;
  const double fd = (NextApex(p, y_star + h).y - NextApex(p, y_star - h).y) / (2 * h);
  int nontrivial = 0;
  for (const auto& m : c.floquet.multipliers) {
    if (m.kind != MultiplierKind::kNonTrivial) continue;
    ++nontrivial;
    EXPECT_NEAR(m.value.real(), fd, 1e-6);
    EXPECT_NEAR(m.value.imag(), 0, 1e-12);
  }
  EXPECT_EQ(nontrivial, 1);
}

TEST_F(Slip, EnergyIsConservedThroughTheStride) {
  Vec p = model_->DefaultParameters();
  Vec y0 = model_->DefaultContinuousState();
  y0[model_->continuous_states().IndexOf("dx")] = 5.0;  // apex at 1 m and 5 m/s: E = 1784.8 J
  SimulatorOptions o;
  o.rtol = 1e-11;
  o.atol = 1e-12;
  o.output_interval = 0.01;
  Simulator sim(*model_, o);
  const SimulationResult r = sim.Simulate(y0, model_->DefaultDiscreteState(), p, 1);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.events.size(), 3);  // touchdown, lift-off, apex
  // Relative drift 1e-9 at rtol 1e-11 (a wrong spring or gravity term gives an O(1) change).
  const double tol = 1e-9 * 1784.8;
  for (int k = 0; k < r.events.size(); ++k) {
    const Vec ym = r.events.y_minus(k), zm = r.events.z_minus(k);
    EXPECT_NEAR(*model_->MechanicalEnergy(ym.data(), zm.data(), p.data()), 1784.8, tol) << "event " << k;
  }
  for (int k = 0; k < r.samples.size(); ++k) {
    // Samples hold the discrete state of their segment.
    const Vec ys = r.samples.y(k), zs = r.samples.z(k);
    EXPECT_NEAR(*model_->MechanicalEnergy(ys.data(), zs.data(), p.data()), 1784.8, tol) << "sample " << k;
  }
}

TEST_F(Slip, SelfStableIntervalEndsAtAFoldAndAPeriodDoubling) {
  // At this energy the self-stable interval of alpha0 is about [66.31, 68.85] deg
  // (studies/slip_running.toml): below it the stable and an unstable gait meet in a fold
  // (multiplier +1) and running stops; above it the multiplier passes through -1.
  const auto multiplier = [](const CycleResult& c) {
    for (const auto& m : c.floquet.multipliers) {
      if (m.kind == MultiplierKind::kNonTrivial) return m.value.real();
    }
    return std::nan("");
  };
  const CycleResult low = Cycle(66.35, 0.95), mid = Cycle(68, 0.95), edge = Cycle(68.8, 0.95),
                    beyond = Cycle(68.9, 0.95);
  for (const CycleResult* c : {&low, &mid, &edge, &beyond}) ASSERT_TRUE(c->converged()) << c->message;
  EXPECT_GT(multiplier(low), 0.85);  // approaching the fold's +1
  EXPECT_LT(multiplier(low), 1.0);
  EXPECT_TRUE(low.floquet.stable);
  EXPECT_TRUE(mid.floquet.stable);
  EXPECT_LT(multiplier(edge), -0.9);  // approaching the period doubling's -1
  EXPECT_GT(multiplier(edge), -1.0);
  EXPECT_TRUE(edge.floquet.stable);
  EXPECT_LT(multiplier(beyond), -1.0);
  EXPECT_FALSE(beyond.floquet.stable);
  EXPECT_NEAR(Largest(mid), 0.1613, 1e-3);
}

// The period doubling at the upper end of the self-stable interval, seen as fixed points of the
// two-stride map: the multiplier squared crosses +1 without a fold, a branch point at the same
// angle, and switching there gives daughters that are fixed points of the two-stride map only,
// on the side where the period doubling's own switch finds its (subcritical) period-2 branch.
TEST_F(Slip, TwoStrideMapBranchPointIsThePeriodDoubling) {
  const CycleResult start = Cycle(68, 0.95);
  ASSERT_TRUE(start.converged()) << start.message;
  const auto problem_options = [](int strides) {
    LimitCycleProblemOptions o;
    o.parameter = "alpha0";
    o.stride_map.simulator.rtol = 1e-11;
    o.stride_map.simulator.atol = 1e-12;
    o.stride_map.strides = strides;
    return o;
  };
  ContinuationOptions c;
  c.target = 69.2;
  c.residual_tolerance = 1e-9;
  c.max_step = 0.2;
  LimitCycleProblem one(*model_, problem_options(1)), two(*model_, problem_options(2));
  const ContinuationResult r1 = Continue(one, one.FreeCoordinates(start.state), 68, c);
  const ContinuationResult r2 = Continue(two, two.FreeCoordinates(start.state), 68, c);
  ASSERT_TRUE(r1.ok()) << r1.message;
  ASSERT_TRUE(r2.ok()) << r2.message;
  ASSERT_EQ(r1.branch.bifurcations.size(), 1u);
  ASSERT_EQ(r2.branch.bifurcations.size(), 1u);
  const Bifurcation& pd = r1.branch.bifurcations[0];
  const Bifurcation& bp = r2.branch.bifurcations[0];
  EXPECT_EQ(pd.type, BifurcationType::kPeriodDoubling);
  EXPECT_EQ(bp.type, BifurcationType::kBranchPoint);
  ASSERT_TRUE(pd.located);
  ASSERT_TRUE(bp.located);
  EXPECT_NEAR(pd.parameter, 68.8536, 1e-4);  // studies/slip_running.toml
  // Each located to a bracket of 1e-8 degrees (two integrations at rtol 1e-11 apart).
  EXPECT_LE(pd.parameter_high - pd.parameter_low, 1e-8);
  EXPECT_LE(bp.parameter_high - bp.parameter_low, 1e-8);
  EXPECT_NEAR(bp.parameter, pd.parameter, 1e-8);

  const BranchSwitch from_pd = SwitchAtPeriodDoubling(one, two, pd, r1.options);
  ASSERT_TRUE(from_pd.ok) << from_pd.message;
  ASSERT_EQ(from_pd.starts.size(), 1u);
  const double side = from_pd.starts[0].parameter - pd.parameter;
  const BranchSwitch from_bp = SwitchAtBranchPoint(two, r2.branch, bp, r2.options);
  ASSERT_TRUE(from_bp.ok) << from_bp.message;
  ASSERT_GE(from_bp.starts.size(), 1u);
  for (const BranchStart& s : from_bp.starts) {
    EXPECT_GT((s.parameter - bp.parameter) * side, 0) << s.parameter;
    Eigen::VectorXd f1, f2;
    ASSERT_EQ(two.Residual(s.x, s.parameter, &f2), EvalStatus::kOk);
    EXPECT_LE(f2.lpNorm<Eigen::Infinity>(), 1e-9);
    ASSERT_EQ(one.Residual(s.x, s.parameter, &f1), EvalStatus::kOk);
    EXPECT_GT(f1.lpNorm<Eigen::Infinity>(), 1e-6);
  }
}

}  // namespace
}  // namespace hybridgait
