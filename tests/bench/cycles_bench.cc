// Limit-cycle search and Floquet multipliers, in units of one stride:
// - BM_Stride: one application of the simplest walker's stride map at its cycle;
// - BM_FindCycle: the search from (theta, dtheta) = (0.2, -0.2) at slope 0.009 (Ceres LM,
//   central-difference or exact Jacobian; no Floquet), with the strides it simulated;
// - BM_Floquet/<model>/<method>: fd and exact multipliers at each built-in model's default state
//   (a cycle for the walkers).
// Read the ratios (search / stride, exact / fd), not the absolute times: the machine is shared.
#include <benchmark/benchmark.h>

#include "builtin_models.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/cycles/floquet.h"

namespace {

using namespace hybridgait;

struct Walker {
  std::unique_ptr<HybridModel> model = BuiltinModels().Create("simplest_walker");
  Eigen::VectorXd z = model->DefaultDiscreteState();
  Eigen::VectorXd p = model->DefaultParameters();
  Eigen::VectorXd Guess() const {
    Eigen::VectorXd y = model->DefaultContinuousState();
    y[model->continuous_states().IndexOf("theta")] = 0.2;
    y[model->continuous_states().IndexOf("dtheta")] = -0.2;
    return y;
  }
};

void BM_Stride(benchmark::State& state) {
  Walker w;
  StrideMap map(*w.model);
  const Eigen::VectorXd y = w.model->DefaultContinuousState();  // the published stable cycle
  StrideResult r;
  for (auto _ : state) {
    map.Apply(y, w.z, w.p, &r);
    benchmark::DoNotOptimize(r.y_end.data());
  }
  if (!r.ok()) state.SkipWithError(r.message.c_str());
}
BENCHMARK(BM_Stride)->Unit(benchmark::kMicrosecond);

void BM_FindCycle(benchmark::State& state) {
  Walker w;
  CycleOptions o;
  o.compute_floquet = false;
  o.jacobian = static_cast<CycleJacobian>(state.range(0));
  state.SetLabel(ToString(o.jacobian));
  CycleFinder finder(*w.model, o);
  const Eigen::VectorXd guess = w.Guess();
  CycleResult c;
  for (auto _ : state) {
    c = finder.Find(guess, w.z, w.p);
    benchmark::DoNotOptimize(c.state.data());
  }
  if (!c.converged()) state.SkipWithError(c.message.c_str());
  state.counters["strides"] = static_cast<double>(c.strides_simulated);
  state.counters["iterations"] = c.iterations;
  state.counters["residual"] = c.residual;
}
BENCHMARK(BM_FindCycle)
    ->Arg(static_cast<int>(CycleJacobian::kCentralDifference))
    ->Arg(static_cast<int>(CycleJacobian::kExact))
    ->Unit(benchmark::kMicrosecond);

void BM_Floquet(benchmark::State& state, const std::string& name, FloquetMethod method) {
  const auto model = BuiltinModels().Create(name);
  StrideMap map(*model);
  Eigen::VectorXd y = model->DefaultContinuousState();
  const Eigen::VectorXd z = model->DefaultDiscreteState(), p = model->DefaultParameters();
  if (name == "bouncing_ball") y[model->continuous_states().IndexOf("v")] = 3.0;  // a bounce
  FloquetOptions o;
  o.method = method;
  FloquetResult r;
  for (auto _ : state) {
    r = ComputeFloquet(map, y, z, p, o);
    benchmark::DoNotOptimize(r.monodromy.data());  // not a double lvalue: GCC + "+r,m" garbles it
  }
  if (!r.ok()) state.SkipWithError(r.message.c_str());
  state.counters["strides"] = static_cast<double>(r.strides_simulated);
  state.counters["max_abs"] = r.max_abs;
}

const bool registered = [] {
  for (const std::string& name : BuiltinModels().Names()) {
    for (FloquetMethod m : {FloquetMethod::kFiniteDifference, FloquetMethod::kExact}) {
      benchmark::RegisterBenchmark(("BM_Floquet/" + name + "/" + ToString(m)).c_str(), BM_Floquet,
                                   name, m)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
