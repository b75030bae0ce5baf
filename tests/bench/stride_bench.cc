// One stride per model, each integrator, through hybridgait::Simulator against hand-written loops
// (hand_loops.h) on hand-written right-hand sides and guards (hand_models.h): the issue's
// measurement table. rtol 1e-10, atol 1e-12, from each model's default state to the end of its
// first stride. Every hand-written pair is checked first: its stride must end at the same time and
// state as the simulator's to within what the tolerance allows (counter `dy`, the largest
// difference of the final states), else the benchmark reports an error.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <benchmark/benchmark.h>

#include "biped_states.h"
#include "builtin_models.h"
#include "hand_loops.h"
#include "hand_models.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/sim/integrator.h"
#include "hybridgait/sim/simulator.h"
#include "simulator_stride.h"

namespace {

using hybridgait::IntegratorMethod;
using namespace hybridgait::bench;

constexpr double kRtol = 1e-10, kAtol = 1e-12, kTMax = 10;

// The three models, created through the registry as the command line does.
struct Setup {
  std::unique_ptr<hybridgait::HybridModel> model;
  Eigen::VectorXd y0, z0, p;
  explicit Setup(const char* name) : model(hybridgait::BuiltinModels().Create(name)) {
    y0 = model->DefaultContinuousState();
    z0 = model->DefaultDiscreteState();
    p = model->DefaultParameters();
  }
};
Setup& Walker() {
  static Setup s("simplest_walker");
  return s;
}
Setup& Biped() {
  static Setup s("passive_biped");
  return s;
}
Setup& Quadruped() {
  static Setup s("bounding_quadruped");
  return s;
}

// ---- problems for the hand-written loops ----

struct WalkerProblem : HandWalker {
  static constexpr int kN = 4, kNg = 1;
  using HandWalker::kDirections;
  explicit WalkerProblem(const double* p) { slope = p[0]; }
  bool Jump(const int* /*roots*/, double /*t*/, double* y) const {
    const double c2 = std::cos(2 * y[0]);
    const double th = y[0], dth = y[1];
    y[0] = -th;
    y[1] = c2 * dth;
    y[2] = -2 * th;
    y[3] = c2 * (1 - c2) * dth;
    return true;
  }
};

// The walker's hand-written problem with its right-hand side behind an indirect call, as the
// simulator's integrator calls a model's (Integrator::Problem::rhs): the same arithmetic, but the
// compiler can no longer inline it into the Runge-Kutta stages. BM_WalkerHandDopri5Opaque against
// BM_WalkerHandDopri5 is what that costs.
struct WalkerOpaqueProblem : WalkerProblem {
  using WalkerProblem::WalkerProblem;
  using RhsCall = void (*)(const WalkerOpaqueProblem&, double, const double*, double*);
  RhsCall rhs = &CallRhs;
  static void CallRhs(const WalkerOpaqueProblem& w, double t, const double* y, double* f) {
    w.HandWalker::Rhs(t, y, f);
  }
  void Rhs(double t, const double* y, double* f) const { rhs(*this, t, y, f); }
};

struct BipedProblem : HandBiped {
  const hybridgait::PassiveBiped& model;
  const double* p;
  BipedProblem(const hybridgait::HybridModel& m, const double* params)
      : HandBiped(params), model(dynamic_cast<const hybridgait::PassiveBiped&>(m)), p(params) {}
  // The impact through the model (one call per stride; the flow is what is compared).
  bool Jump(const int* /*roots*/, double t, double* y) const {
    double y_plus[4];
    model.JumpMap(0, t, y, nullptr, p, y_plus, nullptr);
    std::copy(y_plus, y_plus + 4, y);
    return true;
  }
};

struct QuadrupedProblem {
  static constexpr int kN = HandQuadruped::kN, kNg = HandQuadruped::kNg;
  static constexpr const int* kDirections = HandQuadruped::kDirections;
  const hybridgait::BoundingQuadruped& model;
  const double* p;
  HandQuadruped hand;
  double z[3];
  QuadrupedProblem(const hybridgait::BoundingQuadruped& m, const double* params, const double* z0)
      : model(m), p(params), hand(m, params) {
    std::copy(z0, z0 + 3, z);
  }
  void Reset(const double* z0) { std::copy(z0, z0 + 3, z); }
  void Rhs(double t, const double* y, double* f) { hand.Rhs(t, y, z, f); }
  void Guards(double t, const double* y, double* g) { hand.Guards(t, y, z, g); }
  // The jump maps through the model (touchdown impacts, phase changes, the stride end), in index
  // order as the simulator applies simultaneous events of equal priority.
  bool Jump(const int* roots, double t, double* y) {
    bool ends = false;
    double y_plus[kN], z_plus[3];
    for (int i = 0; i < kNg; ++i) {
      if (roots[i] == 0) continue;
      ends = model.JumpMap(i, t, y, z, p, y_plus, z_plus) || ends;
      std::copy(y_plus, y_plus + kN, y);
      std::copy(z_plus, z_plus + 3, z);
    }
    return ends;
  }
};

const hybridgait::BoundingQuadruped& AsQuadruped(const hybridgait::HybridModel& m) {
  return dynamic_cast<const hybridgait::BoundingQuadruped&>(m);
}

// ---- benchmarks ----

// The simulator's stride, also returned for the checks of the hand-written loops.
hybridgait::SimulationResult SimulatorStride(Setup& s, IntegratorMethod method) {
  hybridgait::SimulatorOptions o;
  o.method = method;
  o.rtol = kRtol;
  o.atol = kAtol;
  o.t_max = kTMax;
  hybridgait::Simulator sim(*s.model, o);
  return sim.Simulate(s.y0, s.z0, s.p, 1);
}

void RunSimulator(benchmark::State& state, Setup& s, IntegratorMethod method) {
  hybridgait::SimulatorOptions o;
  o.method = method;
  o.rtol = kRtol;
  o.atol = kAtol;
  o.t_max = kTMax;
  state.SetLabel(hybridgait::ToString(method));
  hybridgait::Simulator sim(*s.model, o);
  TimeSimulatorStride(state, sim, s.y0, s.z0, s.p);
}

// Runs a hand-written loop; checks its stride against the simulator's with the same method.
template <class Loop>
void Configure(Loop*, const benchmark::State&, bool) {}
template <class P>
void Configure(HandCvode<P>* loop, const benchmark::State& state, bool options) {
  if (options) {
    loop->SetOptions(static_cast<int>(state.range(1)), 1e-3 * static_cast<double>(state.range(2)));
  }
}

template <class Loop, class Problem, class ResetFn>
void RunHand(benchmark::State& state, Setup& s, IntegratorMethod method, Problem* problem,
             ResetFn reset, bool options = false) {
  state.SetLabel(hybridgait::ToString(method));
  Loop loop(problem, kRtol, kAtol);
  Configure(&loop, state, options);
  const hybridgait::SimulationResult ref = SimulatorStride(s, method);
  Eigen::VectorXd y(s.y0.size());
  double t = 0;
  LoopCounters c;
  reset();
  if (!loop.Stride(s.y0.data(), kTMax, y.data(), &t, &c) || !ref.ok()) {
    state.SkipWithError("the hand-written loop or the simulator did not finish the stride");
    return;
  }
  const double dy = (y - ref.y_final).cwiseAbs().maxCoeff();
  state.counters["dy"] = dy;
  state.counters["dt"] = std::abs(t - ref.t_final);
  if (!(dy < 1e-6) || !(std::abs(t - ref.t_final) < 1e-6)) {
    state.SkipWithError("the hand-written stride disagrees with the simulator's");
    return;
  }
  TimeHandStride(state, loop, reset, s.y0.data(), kTMax, y.data());
}

IntegratorMethod Method(const benchmark::State& state) {
  return static_cast<IntegratorMethod>(state.range(0));
}

void BM_WalkerSimulator(benchmark::State& state) { RunSimulator(state, Walker(), Method(state)); }
void BM_BipedSimulator(benchmark::State& state) { RunSimulator(state, Biped(), Method(state)); }
void BM_QuadrupedSimulator(benchmark::State& state) {
  RunSimulator(state, Quadruped(), Method(state));
}

template <template <class> class Loop>
void WalkerHand(benchmark::State& state) {
  WalkerProblem problem(Walker().p.data());
  RunHand<Loop<WalkerProblem>>(state, Walker(), Method(state), &problem, [] {});
}
template <template <class> class Loop>
void BipedHand(benchmark::State& state) {
  BipedProblem problem(*Biped().model, Biped().p.data());
  RunHand<Loop<BipedProblem>>(state, Biped(), Method(state), &problem, [] {});
}
template <template <class> class Loop>
void QuadrupedHand(benchmark::State& state) {
  Setup& s = Quadruped();
  QuadrupedProblem problem(AsQuadruped(*s.model), s.p.data(), s.z0.data());
  RunHand<Loop<QuadrupedProblem>>(state, s, Method(state), &problem,
                                  [&] { problem.Reset(s.z0.data()); });
}

void BM_BipedHandCvodeOptions(benchmark::State& state) {
  BipedProblem problem(*Biped().model, Biped().p.data());
  RunHand<HandCvode<BipedProblem>>(state, Biped(), Method(state), &problem, [] {}, true);
}
void BM_QuadrupedHandCvodeOptions(benchmark::State& state) {
  Setup& s = Quadruped();
  QuadrupedProblem problem(AsQuadruped(*s.model), s.p.data(), s.z0.data());
  RunHand<HandCvode<QuadrupedProblem>>(state, s, Method(state), &problem,
                                       [&] { problem.Reset(s.z0.data()); }, true);
}

void BM_WalkerHandDopri5(benchmark::State& state) { WalkerHand<HandDopri5>(state); }
void BM_WalkerHandDopri5Opaque(benchmark::State& state) {
  WalkerOpaqueProblem problem(Walker().p.data());
  benchmark::DoNotOptimize(problem.rhs);  // unknown to the compiler from here on
  RunHand<HandDopri5<WalkerOpaqueProblem>>(state, Walker(), Method(state), &problem, [] {});
}
void BM_WalkerHandCvode(benchmark::State& state) { WalkerHand<HandCvode>(state); }
void BM_BipedHandDopri5(benchmark::State& state) { BipedHand<HandDopri5>(state); }
void BM_BipedHandCvode(benchmark::State& state) { BipedHand<HandCvode>(state); }
void BM_QuadrupedHandDopri5(benchmark::State& state) { QuadrupedHand<HandDopri5>(state); }
void BM_QuadrupedHandCvode(benchmark::State& state) { QuadrupedHand<HandCvode>(state); }

constexpr int kDopri5 = static_cast<int>(IntegratorMethod::kDopri5);
constexpr int kAdams = static_cast<int>(IntegratorMethod::kAdams);

BENCHMARK(BM_WalkerSimulator)->Arg(kDopri5)->Arg(kAdams)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WalkerHandDopri5)->Arg(kDopri5)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WalkerHandDopri5Opaque)->Arg(kDopri5)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WalkerHandCvode)->Arg(kAdams)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BipedSimulator)->Arg(kDopri5)->Arg(kAdams)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BipedHandDopri5)->Arg(kDopri5)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BipedHandCvode)->Arg(kAdams)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QuadrupedSimulator)->Arg(kDopri5)->Arg(kAdams)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QuadrupedHandDopri5)->Arg(kDopri5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QuadrupedHandCvode)->Arg(kAdams)->Unit(benchmark::kMillisecond);
// SUNDIALS options on the bare loop: {method, CVodeSetMaxOrd (0: default 12), first step after a
// restart in thousandths of the last step before it (0: CVODE's estimate)}.
BENCHMARK(BM_BipedHandCvodeOptions)
    ->Args({kAdams, 5, 0})->Args({kAdams, 8, 0})->Args({kAdams, 0, 1})->Args({kAdams, 0, 10})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QuadrupedHandCvodeOptions)
    ->Args({kAdams, 5, 0})->Args({kAdams, 8, 0})->Args({kAdams, 0, 1})->Args({kAdams, 0, 10})
    ->Unit(benchmark::kMillisecond);

// ---- one right-hand side of the quadruped: the layer against the hand-written Eigen one ----

// States (y, z) sampled along the default stride, all four contact phases among them.
struct QuadrupedStates {
  std::vector<Eigen::VectorXd> y, z;
  QuadrupedStates() {
    Setup& s = Quadruped();
    hybridgait::SimulatorOptions o;
    o.output_interval = 0.01;
    hybridgait::Simulator sim(*s.model, o);
    const hybridgait::SimulationResult r = sim.Simulate(s.y0, s.z0, s.p, 1);
    for (int k = 0; k < r.samples.size(); ++k) {
      y.emplace_back(r.samples.y(k));
      z.emplace_back(r.samples.z(k));
    }
  }
};

// The double path of the layer (Dynamics compiled as one flattened function) against the value
// part of the Jet path (the general template, as for exact Jacobians): the same arithmetic, so
// they agree to rounding; reported as the largest difference relative to max(1, |f|).
double LayerPathsDifference(const hybridgait::HybridModel& m, const Eigen::VectorXd& y,
                            const Eigen::VectorXd& z, const Eigen::VectorXd& p) {
  const int n = static_cast<int>(y.size());
  Eigen::VectorXd f(n), fj(n);
  Eigen::MatrixXd jac(n, n);
  m.FlowMap(0, y.data(), z.data(), p.data(), f.data());
  m.FlowJacobian(0, y.data(), z.data(), p.data(), fj.data(), jac.data());
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    worst = std::max(worst, std::abs(f[i] - fj[i]) / std::max(1.0, std::abs(f[i])));
  }
  return worst;
}

void BM_QuadrupedRhsLayer(benchmark::State& state) {
  Setup& s = Quadruped();
  const QuadrupedStates st;
  double out[16];
  double paths = 0;
  for (size_t k = 0; k < st.y.size(); ++k) {
    paths = std::max(paths, LayerPathsDifference(*s.model, st.y[k], st.z[k], s.p));
  }
  state.counters["paths_diff"] = paths;
  if (!(paths < 1e-13)) state.SkipWithError("the layer's double and Jet paths disagree");
  size_t k = 0;
  for (auto _ : state) {
    s.model->FlowMap(0, st.y[k].data(), st.z[k].data(), s.p.data(), out);
    benchmark::DoNotOptimize(out);
    k = (k + 1) % st.y.size();
  }
  state.counters["states"] = static_cast<double>(st.y.size());
}
BENCHMARK(BM_QuadrupedRhsLayer);

void BM_QuadrupedRhsHand(benchmark::State& state) {
  Setup& s = Quadruped();
  const QuadrupedStates st;
  HandQuadruped hand(AsQuadruped(*s.model), s.p.data());
  double out[16], check[16];
  double worst = 0;
  for (size_t k = 0; k < st.y.size(); ++k) {
    hand.Rhs(0, st.y[k].data(), st.z[k].data(), out);
    s.model->FlowMap(0, st.y[k].data(), st.z[k].data(), s.p.data(), check);
    for (int j = 0; j < 16; ++j) worst = std::max(worst, std::abs(out[j] - check[j]));
  }
  state.counters["diff"] = worst;
  if (!(worst < 1e-10)) state.SkipWithError("hand-written quadruped RHS disagrees with the layer");
  size_t k = 0;
  for (auto _ : state) {
    hand.Rhs(0, st.y[k].data(), st.z[k].data(), out);
    benchmark::DoNotOptimize(out);
    k = (k + 1) % st.y.size();
  }
}
BENCHMARK(BM_QuadrupedRhsHand);

// ---- one right-hand side of the passive biped: the layer against the closed form ----

void BM_BipedRhsLayer(benchmark::State& state) {
  Setup& s = Biped();
  const BipedStates st;
  double out[4];
  double paths = 0;
  for (int k = 0; k < BipedStates::kCount; ++k) {
    paths = std::max(paths, LayerPathsDifference(*s.model, Eigen::Map<const Eigen::Vector4d>(st.y[k]),
                                                 s.z0, s.p));
  }
  state.counters["paths_diff"] = paths;
  if (!(paths < 1e-13)) state.SkipWithError("the layer's double and Jet paths disagree");
  int k = 0;
  for (auto _ : state) {
    s.model->FlowMap(0, st.y[k], nullptr, s.p.data(), out);
    benchmark::DoNotOptimize(out);
    k = (k + 1) % BipedStates::kCount;
  }
}
BENCHMARK(BM_BipedRhsLayer);

void BM_BipedRhsHand(benchmark::State& state) {
  Setup& s = Biped();
  const BipedStates st;
  const HandBiped hand(s.p.data());
  double out[4], check[4], worst = 0;
  for (int k = 0; k < BipedStates::kCount; ++k) {
    hand.Rhs(0, st.y[k], out);
    s.model->FlowMap(0, st.y[k], nullptr, s.p.data(), check);
    for (int j = 0; j < 4; ++j) worst = std::max(worst, std::abs(out[j] - check[j]));
  }
  state.counters["diff"] = worst;
  if (!(worst < 1e-12)) state.SkipWithError("closed-form biped RHS disagrees with the layer");
  int k = 0;
  for (auto _ : state) {
    hand.Rhs(0, st.y[k], out);
    benchmark::DoNotOptimize(out);
    k = (k + 1) % BipedStates::kCount;
  }
}
BENCHMARK(BM_BipedRhsHand);

// ---- the fixed-size Dormand-Prince against the general one ----
// The model's flow and raw guard functions straight on the integrator (no event logic above it):
// Advance to t = 0.5 (stopping at every root on the way, as the simulator does) with the variant
// compiled for the model's state count and with the general one. The two are checked to return
// the same times and states bit for bit first (same arithmetic in the same order).

struct BareProblem {
  const hybridgait::HybridModel* model;
  const double* z;
  const double* p;
  static int Rhs(double t, const double* y, double* f, void* user) {
    const auto* b = static_cast<const BareProblem*>(user);
    b->model->FlowMap(t, y, b->z, b->p, f);
    return 0;
  }
  static int Roots(double t, const double* y, double* g, void* user) {
    const auto* b = static_cast<const BareProblem*>(user);
    b->model->EventFunctions(t, y, b->z, b->p, g);
    return 0;
  }
};

// Runs to t_end; returns the number of roots met, writes every return's time and state into out
// (if not null).
int BareRun(hybridgait::Integrator* integrator, const Setup& s, std::vector<double>* out) {
  const int ny = static_cast<int>(s.y0.size());
  double y[64], t = 0;
  integrator->SetStopTime(0.5);
  integrator->Reset(0.0, s.y0.data());
  int roots = 0;
  for (int k = 0; k < 1000; ++k) {
    const auto outcome = integrator->Advance(0.5, &t, y);
    if (out) {
      out->push_back(t);
      out->insert(out->end(), y, y + ny);
    }
    if (outcome != hybridgait::Integrator::Outcome::kRoot) break;
    ++roots;
  }
  return roots;
}

void BM_Dopri5Bare(benchmark::State& state, Setup& (*setup)(), bool any_size) {
  Setup& s = setup();
  BareProblem bare{s.model.get(), s.z0.data(), s.p.data()};
  std::vector<int> dirs(static_cast<size_t>(s.model->ne()));
  for (size_t i = 0; i < dirs.size(); ++i) {
    dirs[i] = static_cast<int>(s.model->events()[i].direction);
  }
  hybridgait::Integrator::Problem problem;
  problem.ny = static_cast<int>(s.y0.size());
  problem.ng = static_cast<int>(dirs.size());
  problem.rhs = &BareProblem::Rhs;
  problem.roots = &BareProblem::Roots;
  problem.directions = dirs.data();
  problem.user = &bare;
  hybridgait::SimulatorOptions o;
  o.rtol = kRtol;
  o.atol = kAtol;
  const auto fixed = hybridgait::MakeDopri5Integrator(problem, o, false);
  const auto general = hybridgait::MakeDopri5Integrator(problem, o, true);
  std::vector<double> a, b;
  BareRun(fixed.get(), s, &a);
  BareRun(general.get(), s, &b);
  if (a.size() != b.size() || std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) != 0) {
    state.SkipWithError("the fixed-size Dormand-Prince differs from the general one");
    return;
  }
  hybridgait::Integrator& used = any_size ? *general : *fixed;
  int roots = 0;
  for (auto _ : state) {
    roots = BareRun(&used, s, nullptr);
    benchmark::ClobberMemory();
  }
  state.SetLabel(any_size ? "general" : "fixed size");
  state.counters["roots"] = roots;
  state.counters["returns"] = static_cast<double>(a.size() / (s.y0.size() + 1));
}
BENCHMARK_CAPTURE(BM_Dopri5Bare, walker_fixed, Walker, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Dopri5Bare, walker_general, Walker, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Dopri5Bare, biped_fixed, Biped, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Dopri5Bare, biped_general, Biped, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Dopri5Bare, quadruped_fixed, Quadruped, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Dopri5Bare, quadruped_general, Quadruped, true)->Unit(benchmark::kMicrosecond);

// ---- cycle search and Floquet multipliers of the passive biped ----
// find-cycle (Ceres Levenberg-Marquardt on the stride map, central-difference Jacobian, then the
// Floquet multipliers: exact from CVODES sensitivities, or central differences) with dopri5,
// against a hand-written Newton loop on the hand-written Dormand-Prince and closed-form RHS:
// residual P(x) - x, Jacobian by central differences (h = 1e-6 max(1, |x_i|), as find-cycle's
// default), Newton steps until max |r_i| <= 1e-10 max(1, |x_i|) (find-cycle's test), then the
// multipliers from a central-difference Jacobian at the cycle. Both start from the default state
// shifted by 1e-3 in every coordinate, and are checked to reach the same cycle and multipliers.

Eigen::Vector4d BipedGuess() {
  Eigen::Vector4d y = Biped().y0;
  for (int i = 0; i < 4; ++i) y[i] += 1e-3;
  return y;
}

struct HandNewtonResult {
  Eigen::Vector4d cycle;
  double max_abs_multiplier = 0;
  int iterations = 0;
  long strides = 0;
  bool ok = false;
};

// `one_stride(x, &y_end)`: one stride from x, false if it failed.
template <typename OneStride>
HandNewtonResult NewtonLoop(const OneStride& one_stride, const Eigen::Vector4d& guess) {
  HandNewtonResult r;
  const auto stride = [&](const Eigen::Vector4d& x, Eigen::Vector4d* out) {
    ++r.strides;
    return one_stride(x, out);
  };
  const auto jacobian = [&](const Eigen::Vector4d& x, Eigen::Matrix4d* dp) {
    for (int j = 0; j < 4; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
      Eigen::Vector4d xp = x, xm = x, fp, fm;
      xp[j] += h;
      xm[j] -= h;
      if (!stride(xp, &fp) || !stride(xm, &fm)) return false;
      dp->col(j) = (fp - fm) / (2 * h);
    }
    return true;
  };
  Eigen::Vector4d x = guess, px;
  Eigen::Matrix4d dp;
  for (r.iterations = 0; r.iterations < 50; ++r.iterations) {
    if (!stride(x, &px)) return r;
    const Eigen::Vector4d res = px - x;
    bool converged = true;
    for (int i = 0; i < 4; ++i) converged = converged && std::abs(res[i]) <= 1e-10 * std::max(1.0, std::abs(x[i]));
    if (converged) break;
    if (!jacobian(x, &dp)) return r;
    x -= (dp - Eigen::Matrix4d::Identity()).partialPivLu().solve(res);
  }
  if (!jacobian(x, &dp)) return r;
  r.cycle = x;
  r.max_abs_multiplier = dp.eigenvalues().cwiseAbs().maxCoeff();
  r.ok = r.iterations < 50;
  return r;
}

HandNewtonResult HandNewton(HandDopri5<BipedProblem>* loop, const Eigen::Vector4d& guess) {
  LoopCounters c;
  return NewtonLoop(
      [&](const Eigen::Vector4d& x, Eigen::Vector4d* out) {
        double t = 0;
        return loop->Stride(x.data(), kTMax, out->data(), &t, &c);
      },
      guess);
}

// The same Newton loop on hybridgait's own stride map (same integrator, the model's right-hand
// side through the multibody layer): what the search costs beyond its strides is find-cycle
// against this; what the strides cost is this against the hand-written loop.
HandNewtonResult MapNewton(hybridgait::StrideMap* map, hybridgait::StrideResult* buf,
                           const Eigen::Vector4d& guess) {
  const Setup& s = Biped();
  return NewtonLoop(
      [&](const Eigen::Vector4d& x, Eigen::Vector4d* out) {
        map->Apply(x, s.z0, s.p, buf);
        if (!buf->ok()) return false;
        *out = buf->y_end;
        return true;
      },
      guess);
}

hybridgait::CycleOptions BipedCycleOptions(hybridgait::FloquetMethod floquet,
                                           bool exact_jacobian = false) {
  hybridgait::CycleOptions o;
  if (exact_jacobian) o.jacobian = hybridgait::CycleJacobian::kExact;
  o.stride_map.simulator.method = IntegratorMethod::kDopri5;
  o.stride_map.simulator.rtol = kRtol;
  o.stride_map.simulator.atol = kAtol;
  o.floquet.method = floquet;
  return o;
}

// Args: {Floquet method, exact Jacobian in the search, exact multipliers at the map's tolerances
// (default: sensitivity_rtol 1e-12)}.
void BM_BipedFindCycle(benchmark::State& state) {
  Setup& s = Biped();
  hybridgait::CycleOptions o = BipedCycleOptions(
      static_cast<hybridgait::FloquetMethod>(state.range(0)), state.range(1) != 0);
  if (state.range(2) != 0) {
    o.floquet.sensitivity_rtol = 0;
    o.floquet.sensitivity_atol = 0;
  }
  hybridgait::CycleFinder finder(*s.model, o);
  const Eigen::VectorXd guess = BipedGuess();
  hybridgait::CycleResult c;
  for (auto _ : state) {
    c = finder.Find(guess, s.z0, s.p);
    benchmark::DoNotOptimize(c.state.data());
  }
  if (!c.converged() || !c.floquet.ok()) {
    state.SkipWithError(c.message.c_str());
    return;
  }
  state.SetLabel(std::string(ToString(c.floquet.method)) + " multipliers, " +
                 ToString(c.options.jacobian) + " Jacobian");
  state.counters["strides"] = static_cast<double>(c.strides_simulated);
  state.counters["floquet_strides"] = static_cast<double>(c.floquet.strides_simulated);
  state.counters["iterations"] = c.iterations;
  state.counters["max_abs"] = c.floquet.max_abs;
  // Exact Jacobian (one pass): strides integrated with their sensitivities, and of those the
  // ones whose derivatives no Jacobian used (rejected candidates, the final point).
  state.counters["one_pass"] = static_cast<double>(c.one_pass_evaluations);
  state.counters["one_pass_unused"] = static_cast<double>(c.one_pass_unused);
}

// The exact-Jacobian search from farther away (every state of the default + 0.01), where the
// trust region rejects candidates; arg: 0 compass gait, 1 passive biped. No multipliers.
void BM_FindCycleFarGuess(benchmark::State& state) {
  static Setup compass("compass_gait");
  Setup& s = state.range(0) == 0 ? compass : Biped();
  hybridgait::CycleOptions o = BipedCycleOptions(hybridgait::FloquetMethod::kExact, true);
  o.compute_floquet = false;
  hybridgait::CycleFinder finder(*s.model, o);
  Eigen::VectorXd guess = s.y0;
  guess.array() += 0.01;
  hybridgait::CycleResult c;
  for (auto _ : state) {
    c = finder.Find(guess, s.z0, s.p);
    benchmark::DoNotOptimize(c.state.data());
  }
  if (!c.converged()) {
    state.SkipWithError(c.message.c_str());
    return;
  }
  state.SetLabel(s.model->name());
  state.counters["strides"] = static_cast<double>(c.strides_simulated);
  state.counters["iterations"] = c.iterations;
  state.counters["one_pass"] = static_cast<double>(c.one_pass_evaluations);
  state.counters["one_pass_unused"] = static_cast<double>(c.one_pass_unused);
}
BENCHMARK(BM_FindCycleFarGuess)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_BipedHandNewton(benchmark::State& state) {
  Setup& s = Biped();
  BipedProblem problem(*s.model, s.p.data());
  HandDopri5<BipedProblem> loop(&problem, kRtol, kAtol);
  // Same cycle and multipliers as find-cycle's (checked against both of its Floquet methods).
  const HandNewtonResult ref = HandNewton(&loop, BipedGuess());
  double dx = 0, dmu = 0;
  for (auto m : {hybridgait::FloquetMethod::kFiniteDifference, hybridgait::FloquetMethod::kExact}) {
    hybridgait::CycleFinder finder(*s.model, BipedCycleOptions(m));
    const hybridgait::CycleResult c = finder.Find(BipedGuess(), s.z0, s.p);
    if (!ref.ok || !c.converged() || !c.floquet.ok()) {
      state.SkipWithError("the hand-written Newton loop or find-cycle did not converge");
      return;
    }
    dx = std::max(dx, (c.state - Eigen::VectorXd(ref.cycle)).cwiseAbs().maxCoeff());
    dmu = std::max(dmu, std::abs(c.floquet.max_abs - ref.max_abs_multiplier));
  }
  state.counters["dx"] = dx;
  state.counters["dmu"] = dmu;
  if (!(dx < 1e-8) || !(dmu < 1e-5)) {
    state.SkipWithError("the hand-written Newton loop disagrees with find-cycle");
    return;
  }
  HandNewtonResult r;
  for (auto _ : state) {
    r = HandNewton(&loop, BipedGuess());
    benchmark::DoNotOptimize(r.cycle.data());
  }
  state.counters["strides"] = static_cast<double>(r.strides);
  state.counters["iterations"] = r.iterations;
  state.counters["max_abs"] = r.max_abs_multiplier;
}

void BM_BipedMapNewton(benchmark::State& state) {
  Setup& s = Biped();
  hybridgait::StrideMap map(*s.model, BipedCycleOptions(hybridgait::FloquetMethod::kFiniteDifference).stride_map);
  hybridgait::StrideResult buf;
  hybridgait::CycleFinder finder(*s.model, BipedCycleOptions(hybridgait::FloquetMethod::kFiniteDifference));
  const hybridgait::CycleResult c = finder.Find(BipedGuess(), s.z0, s.p);
  HandNewtonResult r = MapNewton(&map, &buf, BipedGuess());
  if (!r.ok || !c.converged()) {
    state.SkipWithError("the Newton loop on the stride map or find-cycle did not converge");
    return;
  }
  state.counters["dx"] = (c.state - Eigen::VectorXd(r.cycle)).cwiseAbs().maxCoeff();
  state.counters["dmu"] = std::abs(c.floquet.max_abs - r.max_abs_multiplier);
  for (auto _ : state) {
    r = MapNewton(&map, &buf, BipedGuess());
    benchmark::DoNotOptimize(r.cycle.data());
  }
  state.counters["strides"] = static_cast<double>(r.strides);
  state.counters["iterations"] = r.iterations;
}

// Exact Floquet multipliers alone at the biped's cycle, from the cycle's stride (given), by a
// FloquetCalculator kept across calls: the sensitivity integration at rtol 1e-12, by
// Dormand-Prince on [y; S] (map method dopri5) or by CVODES (map method Adams). `dmu`: the
// largest multiplier's distance from the central-difference one.
void BM_BipedExactFloquet(benchmark::State& state) {
  Setup& s = Biped();
  hybridgait::CycleOptions o = BipedCycleOptions(hybridgait::FloquetMethod::kFiniteDifference);
  if (state.range(0) == 0) o.stride_map.simulator.method = IntegratorMethod::kAdams;
  hybridgait::CycleFinder finder(*s.model, o);
  const hybridgait::CycleResult c = finder.Find(BipedGuess(), s.z0, s.p);
  if (!c.converged() || !c.floquet.ok()) {
    state.SkipWithError(c.message.c_str());
    return;
  }
  hybridgait::StrideMap& map = finder.stride_map();
  const hybridgait::StrideResult base = map.Apply(c.state, s.z0, s.p);
  hybridgait::FloquetCalculator calc(map);
  hybridgait::FloquetOptions exact;
  exact.method = hybridgait::FloquetMethod::kExact;
  hybridgait::FloquetResult f;
  for (auto _ : state) {
    f = calc.Compute(c.state, s.z0, s.p, exact, &base);
    benchmark::DoNotOptimize(f.monodromy.data());
  }
  if (!f.ok()) {
    state.SkipWithError(f.message.c_str());
    return;
  }
  state.SetLabel(ToString(o.stride_map.simulator.method));
  state.counters["max_abs"] = f.max_abs;
  state.counters["dmu"] = std::abs(f.max_abs - c.floquet.max_abs);
}
BENCHMARK(BM_BipedExactFloquet)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_BipedFindCycle)
    ->Args({static_cast<int>(hybridgait::FloquetMethod::kExact), 0, 0})
    ->Args({static_cast<int>(hybridgait::FloquetMethod::kFiniteDifference), 0, 0})
    ->Args({static_cast<int>(hybridgait::FloquetMethod::kExact), 1, 0})
    ->Args({static_cast<int>(hybridgait::FloquetMethod::kExact), 1, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BipedMapNewton)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BipedHandNewton)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
