// Scan layer throughput (issue 11), wall-clock (the work is on worker threads):
// - BM_Sweep/<threads>/<n>: the compass gait's cycle and Floquet multipliers on an n x n grid of
//   slope and hip mass (4 x 4 and 8 x 8), warm-started along the sweep's chains; points/s. The
//   first point is a cold search (about 5 warm ones) that runs alone, so the larger grid shows
//   the parallel part better;
// - BM_Basin/<threads>: the passive biped's basin, 6 x 6 cells of its two rates around the cycle
//   at 1 degree, up to 60 strides each; strides/s;
// - BM_CycleStart/<warm>: one compass-gait cycle search at slope 0.05, mh 10, from the cycle at the
//   neighbouring grid point (slope 0.045: warm) or from the model's default state (cold).
// Read the ratios (2 threads / 1, warm / cold): the machine is shared.
#include <benchmark/benchmark.h>

#include "builtin_models.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/scan/basin.h"
#include "hybridgait/scan/sweep.h"

namespace {

using namespace hybridgait;

void BM_Sweep(benchmark::State& state) {
  const auto m = BuiltinModels().Create("compass_gait");
  SweepOptions o;
  const int n = static_cast<int>(state.range(1));
  o.axes = {{"slope", LinearValues(0.04, 0.07, n)}, {"mh", LinearValues(8.0, 14.0, n)}};
  o.threads = static_cast<int>(state.range(0));
  long points = 0, converged = 0, strides = 0;
  for (auto _ : state) {
    const SweepResult r = Sweep(*m, m->DefaultContinuousState(), m->DefaultDiscreteState(),
                                m->DefaultParameters(), o);
    points += static_cast<long>(r.points.size());
    for (const SweepPoint& p : r.points) converged += p.converged();
    strides += r.strides_simulated;
  }
  if (converged != points) state.SkipWithError("a sweep point did not converge");
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsRate);
  state.counters["strides/point"] = static_cast<double>(strides) / static_cast<double>(points);
}
BENCHMARK(BM_Sweep)->ArgNames({"threads", "n"})->Args({1, 4})->Args({2, 4})->Args({1, 8})->Args({2, 8})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Basin(benchmark::State& state) {
  const auto m = BuiltinModels().Create("passive_biped");
  const Eigen::VectorXd z = m->DefaultDiscreteState(), p = m->DefaultParameters();
  CycleOptions co;
  co.compute_floquet = false;
  const CycleResult c = FindCycle(*m, m->DefaultContinuousState(), z, p, co);
  if (!c.converged()) {
    state.SkipWithError("no cycle");
    return;
  }
  BasinOptions o;
  o.x_state = "dgamma";
  o.y_state = "dalpha";
  o.x_lo = c.state[1] - 0.12;
  o.x_hi = c.state[1] + 0.12;
  o.y_lo = c.state[3] - 0.2;
  o.y_hi = c.state[3] + 0.2;
  o.nx = o.ny = 6;
  o.max_strides = 60;
  o.threads = static_cast<int>(state.range(0));
  long strides = 0;
  for (auto _ : state) strides += Basin(*m, c.state, z, p, o).strides_simulated;
  state.counters["strides/s"] = benchmark::Counter(static_cast<double>(strides), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Basin)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CycleStart(benchmark::State& state) {
  const auto m = BuiltinModels().Create("compass_gait");
  const Eigen::VectorXd z = m->DefaultDiscreteState();
  Eigen::VectorXd p = m->DefaultParameters();
  const int slope = m->parameters().IndexOf("slope");
  CycleFinder finder(*m);
  p[slope] = 0.045;
  const CycleResult neighbour = finder.Find(m->DefaultContinuousState(), z, p);
  p[slope] = 0.05;
  const Eigen::VectorXd guess = state.range(0) ? neighbour.state : m->DefaultContinuousState();
  long strides = 0, iterations = 0, n = 0;
  bool ok = neighbour.converged();
  for (auto _ : state) {
    const CycleResult r = finder.Find(guess, z, p);
    ok = ok && r.converged();
    strides += r.strides_simulated;
    iterations += r.iterations;
    ++n;
  }
  if (!ok) state.SkipWithError("a search did not converge");
  state.counters["strides"] = static_cast<double>(strides) / static_cast<double>(n);
  state.counters["iterations"] = static_cast<double>(iterations) / static_cast<double>(n);
}
BENCHMARK(BM_CycleStart)->ArgName("warm")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
