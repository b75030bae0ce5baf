// Per-model costs, for every model in BuiltinModels(): one flow-map call (double), one flow
// Jacobian through ceres::Jet, and one stride through the simulator at the default tolerances
// (rtol 1e-10, atol 1e-12) from the model's default state, with CVODE Adams and with dopri5. Run:
//   models_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <string>

#include <benchmark/benchmark.h>

#include "builtin_models.h"
#include "hybridgait/sim/simulator.h"
#include "simulator_stride.h"

namespace hybridgait {
namespace {

struct Setup {
  explicit Setup(const std::string& name)
      : model(BuiltinModels().Create(name)),
        y(model->DefaultContinuousState()),
        z(model->DefaultDiscreteState()),
        p(model->DefaultParameters()),
        zbuf(Eigen::VectorXd::Zero(std::max(1, model->nz()))) {}
  std::unique_ptr<HybridModel> model;
  Eigen::VectorXd y, z, p, zbuf;
};

void FlowMap(benchmark::State& state, const std::string& name) {
  Setup s(name);
  Eigen::VectorXd f(s.model->ny());
  for (auto _ : state) {
    s.model->FlowMap(0.0, s.y.data(), s.zbuf.data(), s.p.data(), f.data());
    benchmark::DoNotOptimize(f.data());
    benchmark::ClobberMemory();
  }
}

void FlowJacobian(benchmark::State& state, const std::string& name) {
  Setup s(name);
  Eigen::VectorXd f(s.model->ny());
  Eigen::MatrixXd jac(s.model->ny(), s.model->ny());
  for (auto _ : state) {
    s.model->FlowJacobian(0.0, s.y.data(), s.zbuf.data(), s.p.data(), f.data(), jac.data());
    benchmark::DoNotOptimize(jac.data());
    benchmark::ClobberMemory();
  }
}

void Stride(benchmark::State& state, const std::string& name, IntegratorMethod method) {
  Setup s(name);
  SimulatorOptions options;
  options.method = method;
  Simulator sim(*s.model, options);
  bench::TimeSimulatorStride(state, sim, s.y, s.z, s.p);
}

}  // namespace
}  // namespace hybridgait

int main(int argc, char** argv) {
  for (const std::string& name : hybridgait::BuiltinModels().Names()) {
    benchmark::RegisterBenchmark(("FlowMap/" + name).c_str(), hybridgait::FlowMap, name);
    benchmark::RegisterBenchmark(("FlowJacobian/" + name).c_str(), hybridgait::FlowJacobian, name);
    for (const auto method : {hybridgait::IntegratorMethod::kAdams,
                              hybridgait::IntegratorMethod::kDopri5}) {
      benchmark::RegisterBenchmark(
          ("Stride/" + name + "/" + hybridgait::ToString(method)).c_str(), hybridgait::Stride,
          name, method)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  return hybridgait::bench::RunRegisteredBenchmarks(argc, argv);
}
