// The simplest walker's period-doubling cascade over slope 0.009 to 0.019 two ways: the
// bifurcation tree (P1 -> P2 -> P4 -> P8, every doubling located and switched at, as
// `hybridgait bifurcations simplest_walker --param slope --to 0.019` runs it) and the brute-force
// orbit diagram of studies/simplest_walker_orbit_diagram.toml (101 slopes, 600 transient and 64
// recorded strides each, each slope from the previous one's last state).
// Counters: strides simulated (in all, and on each branch: strides_p1 ... strides_p8, the rest
// going to the normal forms and the switches), branches.
#include <map>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "builtin_models.h"
#include "hybridgait/continuation/bifurcation_tree.h"
#include "hybridgait/continuation/limit_cycle_problem.h"
#include "hybridgait/scan/orbit_diagram.h"

namespace hybridgait {
namespace {

constexpr double kFrom = 0.009, kTo = 0.019;

void BM_SimplestWalkerTree(benchmark::State& state) {
  auto model = BuiltinModels().Create("simplest_walker");
  BifurcationTreeOptions o;
  o.continuation.target = kTo;
  o.continuation.residual_tolerance = 1e-9;  // as `hybridgait bifurcations` (10 rtol)
  o.continuation.max_step = 0.02;
  o.max_period = 8;
  o.max_depth = 3;
  LimitCycleProblemOptions lopt;
  lopt.parameter = "slope";
  const PeriodicProblemFactory make = [&](int period) -> std::unique_ptr<ContinuationProblem> {
    LimitCycleProblemOptions p = lopt;
    p.stride_map.strides = period;
    return std::make_unique<LimitCycleProblem>(*model, p);
  };
  LimitCycleProblem p1(*model, lopt);
  const Eigen::VectorXd x0 = p1.FreeCoordinates(model->DefaultContinuousState());
  long strides = 0, branches = 0;
  std::map<int, long> per_branch;  // period -> strides of its branch
  for (auto _ : state) {
    const BifurcationTree t = ContinueBifurcationTree(make, x0, kFrom, o);
    if (t.branches.size() != 4) {
      state.SkipWithError(("expected P1, P2, P4, P8: " + t.message).c_str());
      return;
    }
    strides += t.problem_work;
    branches += static_cast<long>(t.branches.size());
    for (const TreeBranch& b : t.branches) per_branch[b.period] += b.result.counters.problem_work;
  }
  for (const auto& [period, n] : per_branch) {
    state.counters["strides_p" + std::to_string(period)] =
        static_cast<double>(n) / static_cast<double>(state.iterations());
  }
  state.counters["strides"] = static_cast<double>(strides) / static_cast<double>(state.iterations());
  state.counters["branches"] = static_cast<double>(branches) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SimplestWalkerTree)->Unit(benchmark::kMillisecond);

void BM_SimplestWalkerOrbitDiagram(benchmark::State& state) {
  auto model = BuiltinModels().Create("simplest_walker");
  OrbitDiagramOptions o;
  o.parameter = "slope";
  for (int k = 0; k <= 100; ++k) o.values.push_back(kFrom + (kTo - kFrom) * k / 100.0);
  o.transient_strides = 600;
  o.recorded_strides = 64;
  o.tolerance = 1e-6;
  o.max_period = 16;
  o.follow = true;
  long strides = 0;
  for (auto _ : state) {
    const OrbitDiagramResult d =
        OrbitDiagram(*model, model->DefaultContinuousState(), model->DefaultDiscreteState(),
                     model->DefaultParameters(), o);
    strides += d.strides_simulated;
  }
  state.counters["strides"] = static_cast<double>(strides) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SimplestWalkerOrbitDiagram)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hybridgait

BENCHMARK_MAIN();
