// The benchmarks' one timed stride, of a Simulator or of a hand-written loop: the loop every
// stride benchmark runs and the counters it reports, so that the figures of different benchmarks
// mean the same.
#pragma once

#include <algorithm>

#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include "hand_loops.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait::bench {

// Times one stride of `sim` from (y0, z0, p) per iteration, skips with the simulator's message
// if the stride fails, and reports the last stride's steps, right-hand sides, guard evaluations
// and events. Returns that stride.
inline SimulationResult TimeSimulatorStride(benchmark::State& state, Simulator& sim,
                                            const Eigen::VectorXd& y0, const Eigen::VectorXd& z0,
                                            const Eigen::VectorXd& p) {
  SimulationResult r;
  for (auto _ : state) {
    sim.Simulate(y0, z0, p, 1, &r);
    benchmark::DoNotOptimize(r.y_final.data());
  }
  if (!r.ok()) state.SkipWithError(r.message.c_str());
  state.counters["steps"] = static_cast<double>(r.counters.steps);
  state.counters["rhs"] = static_cast<double>(r.counters.rhs_evals);
  state.counters["guards"] = static_cast<double>(r.counters.root_evals);
  state.counters["events"] = static_cast<double>(r.counters.events);
  return r;
}

// Times one stride of a hand-written loop (hand_loops.h) from y0 into y per iteration, with
// `reset()` before each, and reports its steps, right-hand sides, guard evaluations and events
// per stride.
template <class Loop, class ResetFn>
void TimeHandStride(benchmark::State& state, Loop& loop, ResetFn reset, const double* y0,
                    double t_max, double* y) {
  long iterations = 0;
  LoopCounters c;
  double t = 0;
  for (auto _ : state) {
    reset();
    loop.Stride(y0, t_max, y, &t, &c);
    benchmark::DoNotOptimize(y);
    ++iterations;
  }
  const double n = static_cast<double>(std::max(iterations, 1L));
  state.counters["steps"] = static_cast<double>(c.steps) / n;
  state.counters["rhs"] = static_cast<double>(c.rhs) / n;
  state.counters["guards"] = static_cast<double>(c.guards) / n;
  state.counters["events"] = static_cast<double>(c.events) / n;
}

// main() of a program that registers its benchmarks at run time: runs the registered ones with
// Google Benchmark's command line. Returns main's exit code (1 for an unknown argument).
inline int RunRegisteredBenchmarks(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace hybridgait::bench
