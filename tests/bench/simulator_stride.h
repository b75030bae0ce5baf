// The benchmarks' one timed stride of a Simulator: the loop every stride benchmark runs and the
// counters it reports, so that the figures of different benchmarks mean the same.
#pragma once

#include <benchmark/benchmark.h>

#include <Eigen/Core>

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

}  // namespace hybridgait::bench
