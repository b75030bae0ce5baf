// The Bounding Quadruped's stride at its floor: hybridgait's Simulator against the independent
// implementation of quadruped_floor.h (sympy-generated terms, structured constrained solve) on the
// loops of hand_loops.h (Dormand-Prince 5(4) going through the actuator-power kinks without a
// restart; a raw CVODE Adams loop re-initialised only at real jumps). One stride from the default
// periodic gait's fixed point (found once by hybridgait's cycle search with dopri5), rtol 1e-10,
// atol 1e-12. Each floor row first checks its stride against the simulator's (counter dy: the
// largest end-state difference) and reports an error beyond 5e-8 (the integration error of
// posWork at these tolerances is 1e-8: quadruped_floor_test).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <Eigen/Core>
#include <benchmark/benchmark.h>

#include "builtin_models.h"
#include "hand_loops.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/sim/simulator.h"
#include "simulator_stride.h"
#include "quadruped_floor.h"

namespace {

using hybridgait::IntegratorMethod;
using namespace hybridgait::bench;

constexpr double kRtol = 1e-10, kAtol = 1e-12, kTMax = 10;

struct Gait {
  std::unique_ptr<hybridgait::HybridModel> model =
      hybridgait::BuiltinModels().Create("bounding_quadruped");
  Eigen::VectorXd y0, z0, p;
  std::string error;
  Gait() {
    z0 = model->DefaultDiscreteState();
    p = model->DefaultParameters();
    hybridgait::CycleOptions o;
    o.stride_map.simulator.method = IntegratorMethod::kDopri5;
    o.stride_map.simulator.rtol = kRtol;
    o.stride_map.simulator.atol = kAtol;
    o.compute_floquet = false;
    hybridgait::CycleFinder finder(*model, o);
    const hybridgait::CycleResult c = finder.Find(model->DefaultContinuousState(), z0, p);
    if (!c.converged()) error = "no periodic gait: " + c.message;
    y0 = c.state;
  }
};
Gait& TheGait() {
  static Gait g;
  return g;
}

hybridgait::SimulatorOptions Options(IntegratorMethod method) {
  hybridgait::SimulatorOptions o;
  o.method = method;
  o.rtol = kRtol;
  o.atol = kAtol;
  o.t_max = kTMax;
  return o;
}

IntegratorMethod Method(const benchmark::State& state) {
  return static_cast<IntegratorMethod>(state.range(0));
}

// The gait, with the benchmark labelled by its method; nullptr, the benchmark skipped with the
// reason, where the gait was not found.
const Gait* LabelledGait(benchmark::State& state) {
  const Gait& g = TheGait();
  if (!g.error.empty()) {
    state.SkipWithError(g.error.c_str());
    return nullptr;
  }
  state.SetLabel(hybridgait::ToString(Method(state)));
  return &g;
}

void BM_QuadrupedStrideHybridgait(benchmark::State& state) {
  const Gait* g = LabelledGait(state);
  if (g == nullptr) return;
  hybridgait::Simulator sim(*g->model, Options(Method(state)));
  TimeSimulatorStride(state, sim, g->y0, g->z0, g->p);
}

std::string Sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

template <class Loop>
void FloorStride(benchmark::State& state) {
  const Gait* gait = LabelledGait(state);
  if (gait == nullptr) return;
  const Gait& g = *gait;
  hybridgait::Simulator sim(*g.model, Options(Method(state)));
  const hybridgait::SimulationResult ref = sim.Simulate(g.y0, g.z0, g.p, 1);
  quadruped_floor::Floor floor;
  Loop loop(&floor, kRtol, kAtol);
  Eigen::VectorXd y(quadruped_floor::kN);
  double t = 0;
  LoopCounters c;
  if (!ref.ok() || !loop.Stride(g.y0.data(), kTMax, y.data(), &t, &c)) {
    state.SkipWithError("the floor or the simulator did not finish the stride");
    return;
  }
  const double dy = (y - ref.y_final).cwiseAbs().maxCoeff();
  state.counters["dy"] = dy;
  if (!(dy < 5e-8) || !(std::abs(t - ref.t_final) < 1e-8)) {
    const std::string m = "the floor's stride disagrees with the simulator's: end states " +
                          Sci(dy) + " apart, stride times " +
                          Sci(std::abs(t - ref.t_final)) + ", events " +
                          std::to_string(c.events) + " against " +
                          std::to_string(ref.counters.events);
    state.SkipWithError(m.c_str());
    return;
  }
  TimeHandStride(state, loop, [&floor] { floor.Reset(); }, g.y0.data(), kTMax, y.data());
}

void BM_QuadrupedStrideFloorDopri5(benchmark::State& state) {
  FloorStride<HandDopri5<quadruped_floor::Floor>>(state);
}
void BM_QuadrupedStrideFloorCvode(benchmark::State& state) {
  FloorStride<HandCvode<quadruped_floor::Floor>>(state);
}

// One right-hand side of the floor in double stance, the most expensive phase.
void BM_QuadrupedFloorRhs(benchmark::State& state) {
  Gait& g = TheGait();
  quadruped_floor::Floor floor;
  const int roots[quadruped_floor::Floor::kNg] = {1, 0, 1, 0, 0, 0, 0, 0, 0};
  Eigen::VectorXd y = g.y0, f(quadruped_floor::kN);
  floor.Jump(roots, 0, y.data());
  y = g.y0;
  for (auto _ : state) {
    y[quadruped_floor::kTime] += 1e-9;  // a new state each time (no cached terms)
    floor.Rhs(0, y.data(), f.data());
    benchmark::DoNotOptimize(f.data());
  }
}

constexpr int kDopri5 = static_cast<int>(IntegratorMethod::kDopri5);
constexpr int kAdams = static_cast<int>(IntegratorMethod::kAdams);

BENCHMARK(BM_QuadrupedStrideHybridgait)->Arg(kDopri5)->Arg(kAdams)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QuadrupedStrideFloorDopri5)->Arg(kDopri5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QuadrupedStrideFloorCvode)->Arg(kAdams)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QuadrupedFloorRhs);

}  // namespace

BENCHMARK_MAIN();
