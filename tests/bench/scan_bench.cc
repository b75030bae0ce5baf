// Scan layer throughput, wall-clock (the work is on worker threads):
// - BM_Sweep/<threads>/<n>: the compass gait's cycle and Floquet multipliers on an n x n grid of
//   slope and hip mass (4 x 4, 8 x 8 and 16 x 16), warm-started along the sweep's chains; points/s. The
//   first point is a cold search (about 5 warm ones) that runs alone, so the larger grid shows
//   the parallel part better;
// - BM_Sweep1/<threads>/<n>: the same over slope alone, n values (16 and 64): one parameter, cut
//   into blocks of about sqrt(n) values (SweepRowLength) whose first points form the chain;
//   points/s;
// - BM_Basin/<threads>: the passive biped's basin, 6 x 6 cells of its two rates around the cycle
//   at 1 degree, up to 60 strides each; strides/s;
// - BM_CycleStart/<warm>: one compass-gait cycle search at slope 0.05, mh 10, from the cycle at the
//   neighbouring grid point (slope 0.045: warm) or from the model's default state (cold).
// - BM_SweepSchedule/<n>: the n x n sweep on one thread with every point's CPU time (the thread's
//   CPU clock between reports, which another process' load does not inflate), and from them the
//   wall time two idle workers would take: "dag_2w" with the sweep's schedule (a point runs as soon
//   as the point before it in its chain is done; column first, then the row point with the most
//   of its row left), "column_first_2w" with the earlier one (the whole column, then the rows on
//   two workers as they become free). Counters: 1-worker time / 2-worker time;
// - BM_SweepSchedule1/<n>: the same for the one-parameter sweep of n values (16, 64) on its blocks.
// Read the ratios (2 threads / 1, warm / cold): the machine is shared.
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <vector>

#include "builtin_models.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/scan/basin.h"
#include "hybridgait/scan/sweep.h"

namespace {

using namespace hybridgait;

// The sweep `o` from the model's default state, repeated; points/s and strides per point.
void RunSweeps(benchmark::State& state, const HybridModel& m, const SweepOptions& o) {
  long points = 0, converged = 0, strides = 0;
  for (auto _ : state) {
    const SweepResult r = Sweep(m, m.DefaultContinuousState(), m.DefaultDiscreteState(),
                                m.DefaultParameters(), o);
    points += static_cast<long>(r.points.size());
    for (const SweepPoint& p : r.points) converged += p.converged();
    strides += r.strides_simulated;
  }
  if (converged != points) state.SkipWithError("a sweep point did not converge");
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsRate);
  state.counters["strides/point"] = static_cast<double>(strides) / static_cast<double>(points);
}

void BM_Sweep(benchmark::State& state) {
  const auto m = BuiltinModels().Create("compass_gait");
  SweepOptions o;
  const int n = static_cast<int>(state.range(1));
  o.axes = {{"slope", LinearValues(0.04, 0.07, n)}, {"mh", LinearValues(8.0, 14.0, n)}};
  o.threads = static_cast<int>(state.range(0));
  RunSweeps(state, *m, o);
}
BENCHMARK(BM_Sweep)->ArgNames({"threads", "n"})->Args({1, 4})->Args({2, 4})->Args({1, 8})->Args({2, 8})
    ->Args({1, 16})->Args({2, 16})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Sweep1(benchmark::State& state) {
  const auto m = BuiltinModels().Create("compass_gait");
  SweepOptions o;
  const int n = static_cast<int>(state.range(1));
  o.axes = {{"slope", LinearValues(0.04, 0.07, n)}};
  o.threads = static_cast<int>(state.range(0));
  RunSweeps(state, *m, o);
}
BENCHMARK(BM_Sweep1)->ArgNames({"threads", "n"})->Args({1, 16})->Args({2, 16})->Args({1, 64})
    ->Args({2, 64})->Unit(benchmark::kMillisecond)->UseRealTime();

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Two workers taking ready points by `before` (true: a runs before b); cost[k] of point k of an
// n1 x n2 grid (k = j * n1 + i), point (i, j) ready after (i - 1, j), (0, j) after (0, j - 1).
template <typename Before>
double TwoWorkerDag(const std::vector<double>& cost, long n1, long n2, Before before) {
  const long n = n1 * n2;
  if (n <= 0 || cost.size() != static_cast<size_t>(n)) return 0;
  // ready_at[k]: when point k's start is known; negative: not yet (its predecessor not run).
  std::vector<double> ready_at(static_cast<size_t>(n), -1.0);
  std::vector<char> done(static_cast<size_t>(n), 0);
  ready_at.front() = 0;
  double free_at[2] = {0, 0};
  for (long step = 0; step < n; ++step) {
    const int w = free_at[0] <= free_at[1] ? 0 : 1;  // the worker free first takes a point
    long best = -1;
    for (long k = 0; k < n; ++k) {  // the best point ready by then
      const size_t u = static_cast<size_t>(k);
      if (!done[u] && ready_at[u] >= 0 && ready_at[u] <= free_at[w] && (best < 0 || before(k, best))) best = k;
    }
    double start = free_at[w];
    if (best < 0) {  // none yet: wait for the first that becomes ready
      for (long k = 0; k < n; ++k) {
        const size_t u = static_cast<size_t>(k);
        if (!done[u] && ready_at[u] >= 0 && (best < 0 || ready_at[u] < ready_at[static_cast<size_t>(best)])) best = k;
      }
      start = ready_at[static_cast<size_t>(best)];
    }
    const double end = start + cost[static_cast<size_t>(best)];
    done[static_cast<size_t>(best)] = 1;
    free_at[w] = end;
    const long i = best % n1, j = best / n1;
    if (i == 0 && j + 1 < n2) ready_at[static_cast<size_t>(best + n1)] = end;
    if (i + 1 < n1) ready_at[static_cast<size_t>(best + 1)] = end;
  }
  return std::max(free_at[0], free_at[1]);
}

// The CPU time of every point of the sweep `o` on one thread (the thread's clock between the
// reports of consecutive points).
std::vector<double> PointCpuCosts(const HybridModel& m, SweepOptions o) {
  o.threads = 1;
  std::vector<double> cost(static_cast<size_t>(o.Size()), 0);
  GridControl<SweepPoint> control;
  double last = ThreadCpuSeconds();
  control.on_point = [&](long k, const SweepPoint&) {
    const double now = ThreadCpuSeconds();
    cost[static_cast<size_t>(k)] = now - last;
    last = now;
  };
  Sweep(m, m.DefaultContinuousState(), m.DefaultDiscreteState(), m.DefaultParameters(), o, control);
  return cost;
}

// The sweep's order of ready points on rows of n1: column first, then the row point with the
// most of its row left.
auto SweepOrder(long n1) {
  return [n1](long a, long b) {
    const long ia = a % n1, ib = b % n1;
    if ((ia == 0) != (ib == 0)) return ia == 0;
    return ia != ib ? ia < ib : a < b;
  };
}

void BM_SweepSchedule(benchmark::State& state) {
  const auto m = BuiltinModels().Create("compass_gait");
  SweepOptions o;
  const long n = state.range(0);
  o.axes = {{"slope", LinearValues(0.04, 0.07, static_cast<int>(n))},
            {"mh", LinearValues(8.0, 14.0, static_cast<int>(n))}};
  double one = 0, dag = 0, column_first = 0;
  for (auto _ : state) {
    const std::vector<double> cost = PointCpuCosts(*m, o);
    double total = 0, column = 0;
    for (long k = 0; k < n * n; ++k) {
      total += cost[static_cast<size_t>(k)];
      if (k % n == 0) column += cost[static_cast<size_t>(k)];
    }
    one += total;
    dag += TwoWorkerDag(cost, n, n, SweepOrder(n));
    // The column, then whole rows handed out in order to whichever worker is free.
    double t[2] = {column, column};
    for (long j = 0; j < n; ++j) {
      double row = 0;
      for (long i = 1; i < n; ++i) row += cost[static_cast<size_t>(j * n + i)];
      *std::min_element(t, t + 2) += row;
    }
    column_first += std::max(t[0], t[1]);
  }
  state.counters["dag_2w"] = one / dag;
  state.counters["column_first_2w"] = one / column_first;
}
BENCHMARK(BM_SweepSchedule)->ArgName("n")->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond)->Iterations(3);

// The one-parameter sweep of n values (a square: b x b blocks) the same way: "blocks_2w", 1-worker
// time / the wall time of two idle workers on its blocks.
void BM_SweepSchedule1(benchmark::State& state) {
  const auto m = BuiltinModels().Create("compass_gait");
  SweepOptions o;
  const long n = state.range(0);
  o.axes = {{"slope", LinearValues(0.04, 0.07, static_cast<int>(n))}};
  const long b = SweepRowLength(o);
  if (b * b != n) state.SkipWithError("n must be a square");
  double one = 0, dag = 0;
  for (auto _ : state) {
    const std::vector<double> cost = PointCpuCosts(*m, o);
    for (double c : cost) one += c;
    dag += TwoWorkerDag(cost, b, b, SweepOrder(b));
  }
  state.counters["blocks_2w"] = one / dag;
}
BENCHMARK(BM_SweepSchedule1)->ArgName("n")->Arg(16)->Arg(64)->Unit(benchmark::kMillisecond)->Iterations(3);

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
