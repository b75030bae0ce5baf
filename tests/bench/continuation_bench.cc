// Continuation across slope: the simplest walker from slope 0.002 to 0.017 (past its period
// doubling at 0.01509, which is located on the way), the rimless wheel from 0.08 to 0.3 and the
// passive biped from 1 to 3 degrees (also with the exact Jacobian and Dormand-Prince).
// Counters: points per second, strides per point, corrector iterations per point.
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>
#include <utility>

#include <benchmark/benchmark.h>

#include "builtin_models.h"
#include "curve_case.h"
#include "hybridgait/continuation/bifurcation_curve.h"
#include "hybridgait/continuation/continuation.h"
#include "hybridgait/continuation/limit_cycle_problem.h"

namespace hybridgait {
namespace {

LimitCycleProblemOptions SlopeOptions() {
  LimitCycleProblemOptions o;
  o.parameter = "slope";
  return o;  // rtol 1e-10, atol 1e-12 (the simulator's defaults)
}

ContinuationOptions BranchOptions(double target, CorrectorMethod corrector) {
  ContinuationOptions o;
  o.target = target;
  o.residual_tolerance = 1e-9;  // 10 rtol, as `hybridgait continue` uses
  o.max_step = 0.02;            // as `hybridgait continue` uses
  o.corrector = corrector;
  return o;
}

// Times the branch Continue(problem, x0, lambda0, options) per iteration and reports points per
// second, strides and corrector iterations per point; skips with the message where a branch fails
// or (bifurcations >= 0) does not hold that many bifurcations.
void TimeBranch(benchmark::State& state, ContinuationProblem& problem, const Eigen::VectorXd& x0,
                double lambda0, const ContinuationOptions& options, int bifurcations = -1) {
  long points = 0, strides = 0, iterations = 0;
  for (auto _ : state) {
    const ContinuationResult r = Continue(problem, x0, lambda0, options);
    if (!r.ok() || (bifurcations >= 0 && r.branch.bifurcations.size() !=
                                             static_cast<size_t>(bifurcations))) {
      state.SkipWithError(r.message.c_str());
      return;
    }
    points += r.counters.points;
    strides += r.counters.problem_work;
    iterations += r.counters.corrector_iterations;
  }
  state.counters["points_per_s"] =
      benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsRate);
  state.counters["strides_per_point"] = static_cast<double>(strides) / static_cast<double>(points);
  state.counters["iterations_per_point"] =
      static_cast<double>(iterations) / static_cast<double>(points);
}

// The argument "ceres": the corrector, CorrectorMethod::kNewton then kCeres.
void BothCorrectors(benchmark::internal::Benchmark* b) {
  b->ArgName("ceres")
      ->Arg(static_cast<int>(CorrectorMethod::kNewton))
      ->Arg(static_cast<int>(CorrectorMethod::kCeres));
}

void BM_SimplestWalkerBranch(benchmark::State& state) {
  const auto corrector = static_cast<CorrectorMethod>(state.range(0));
  auto model = BuiltinModels().Create("simplest_walker");
  LimitCycleProblem problem(*model, SlopeOptions());
  // The start at 0.002, reached once from Garcia's gait at 0.009 (not timed).
  const ContinuationResult start =
      Continue(problem, problem.FreeCoordinates(model->DefaultContinuousState()), 0.009,
               BranchOptions(0.002, CorrectorMethod::kNewton));
  if (!start.ok()) {
    state.SkipWithError(start.message.c_str());
    return;
  }
  const Eigen::VectorXd x0 = start.branch.points.back().x;
  TimeBranch(state, problem, x0, 0.002, BranchOptions(0.017, corrector), 1);
}
BENCHMARK(BM_SimplestWalkerBranch)->Apply(BothCorrectors)->Unit(benchmark::kMillisecond);

void BM_RimlessWheelBranch(benchmark::State& state) {
  const auto corrector = static_cast<CorrectorMethod>(state.range(0));
  auto model = BuiltinModels().Create("rimless_wheel");
  LimitCycleProblem problem(*model, SlopeOptions());
  const Eigen::VectorXd x0 = problem.FreeCoordinates(model->DefaultContinuousState());
  TimeBranch(state, problem, x0, 0.08, BranchOptions(0.3, corrector));
}
BENCHMARK(BM_RimlessWheelBranch)->Apply(BothCorrectors)->Unit(benchmark::kMillisecond);

// The passive biped's branch from 1 to 3 degrees of slope with the Newton corrector.
void RunPassiveBipedBranch(benchmark::State& state, const LimitCycleProblemOptions& options) {
  if (!BuiltinModels().Contains("passive_biped")) {
    state.SkipWithError("passive_biped is not registered in this tree (it comes with lib/multibody)");
    return;
  }
  auto model = BuiltinModels().Create("passive_biped");
  LimitCycleProblem problem(*model, options);
  const double one_degree = M_PI / 180;
  const CycleResult start = problem.FindCycle(model->DefaultContinuousState(), one_degree);
  if (!start.converged()) {
    state.SkipWithError(start.message.c_str());
    return;
  }
  const Eigen::VectorXd x0 = problem.FreeCoordinates(start.state);
  TimeBranch(state, problem, x0, one_degree,
             BranchOptions(3 * one_degree, CorrectorMethod::kNewton));
}

void BM_PassiveBipedBranch(benchmark::State& state) { RunPassiveBipedBranch(state, SlopeOptions()); }
BENCHMARK(BM_PassiveBipedBranch)->Unit(benchmark::kMillisecond);

// The same branch with the exact Jacobian (sensitivities and saltation matrices) and the
// Dormand-Prince method: the corrector's residual and Jacobian of a point from one integration of
// the stride with its sensitivities, where the two-pass path integrated the point, then every
// flow segment again with the sensitivities.
void BM_PassiveBipedBranchExact(benchmark::State& state) {
  LimitCycleProblemOptions o = SlopeOptions();
  o.jacobian = LimitCycleJacobian::kExact;
  o.stride_map.simulator.method = IntegratorMethod::kDopri5;
  RunPassiveBipedBranch(state, o);
}
BENCHMARK(BM_PassiveBipedBranchExact)->Unit(benchmark::kMillisecond);

// The compass gait's period-doubling curve in (mh, slope) from mh = 10 to 12 kg, against its
// branch in slope at mh = 10 through the same doubling (both with the exact Jacobian, CVODE Adams,
// rtol 1e-10): the cost per point of a two-parameter curve over a one-parameter branch's, both
// timed in the same run (process CPU time of each Continue call). The curve's start (the doubling
// located on the branch in slope) is found once, outside the loop. Counters: each one's CPU time,
// strides (exact stride Jacobians included), corrector iterations and Jacobians per point, and
// the ratio of the per-point times.
double CpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

void BM_CompassCurvePerPoint(benchmark::State& state) {
  auto m = BuiltinModels().Create("compass_gait");
  CurveCase k(BifurcationType::kPeriodDoubling, "mh", "slope", 12, 0.0766, 1e-9, 0.2);
  k.continuation.parameter_weight = 0.1;
  const BifurcationCurveResult start = k.Continue(*m);
  if (start.status != ContinuationStatus::kReachedEnd) {
    state.SkipWithError(start.message.c_str());
    return;
  }
  LimitCycleProblemOptions lo = SlopeOptions();
  lo.jacobian = LimitCycleJacobian::kExact;
  BifurcationCurveProblem problem(*m, k.curve, m->DefaultParameters(), m->DefaultContinuousState(),
                                  m->DefaultDiscreteState());
  LimitCycleProblem branch(*m, lo);
  Eigen::VectorXd u0;
  std::string why;
  const Eigen::VectorXd x0 = branch.FreeCoordinates(start.start.data.state);
  if (!problem.Start(x0, start.start.parameter, 10, &u0, &why)) {
    state.SkipWithError(why.c_str());
    return;
  }
  const ContinuationOptions b = BranchOptions(0.0766 + 0.01, CorrectorMethod::kNewton);
  ContinuationOptions c = k.continuation;
  c.detect_bifurcations = false;  // as ContinueBifurcationCurve follows its curve
  struct Totals {
    double seconds = 0;
    long points = 0, strides = 0, iterations = 0, jacobians = 0, rejected = 0;
    void Add(const ContinuationResult& r, double s) {
      seconds += s;
      points += r.counters.points;
      strides += r.counters.problem_work;
      iterations += r.counters.corrector_iterations;
      jacobians += r.counters.jacobian_evaluations;
      rejected += r.counters.steps_rejected;
    }
    double PerPoint(double v) const { return v / static_cast<double>(points); }
  } tb, tc;
  for (auto _ : state) {
    double t0 = CpuSeconds();
    const ContinuationResult rb = Continue(branch, x0, start.start.parameter, b);
    double t1 = CpuSeconds();
    const ContinuationResult rc = Continue(problem, u0, 10, c);
    double t2 = CpuSeconds();
    if (!rb.ok() || !rc.ok()) {
      state.SkipWithError((rb.ok() ? rc : rb).message.c_str());
      return;
    }
    tb.Add(rb, t1 - t0);
    tc.Add(rc, t2 - t1);
  }
  for (auto [name, t] : {std::pair<const char*, const Totals*>{"branch", &tb}, {"curve", &tc}}) {
    const std::string n = name;
    state.counters[n + "_ms_per_point"] = 1e3 * t->PerPoint(t->seconds);
    state.counters[n + "_strides_per_point"] = t->PerPoint(static_cast<double>(t->strides));
    state.counters[n + "_iterations_per_point"] = t->PerPoint(static_cast<double>(t->iterations));
    state.counters[n + "_jacobians_per_point"] = t->PerPoint(static_cast<double>(t->jacobians));
    state.counters[n + "_rejected"] = static_cast<double>(t->rejected);
  }
  state.counters["ratio"] = tc.PerPoint(tc.seconds) / tb.PerPoint(tb.seconds);
}
BENCHMARK(BM_CompassCurvePerPoint)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hybridgait

BENCHMARK_MAIN();
