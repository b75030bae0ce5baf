// Model files against their built-in twins: one flow-map call, one flow Jacobian (Jet) and one
// stride through the simulator (CVODE Adams and dopri5, rtol 1e-10) from the default state, for
// the built-in model ("builtin"), its file (models/files/NAME.toml, "file") and, for the compass
// gait and the quadruped, the file compiled into a plugin by hybridgait_add_model(TARGET
// FILE.toml) ("generated"); and the cost of loading and checking a model file (reading, parsing,
// deriving the equations symbolically). Run:
//   modelfile_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <string>

#include <benchmark/benchmark.h>

#include "builtin_models.h"
#include "hybridgait/core/plugin_loader.h"
#include "hybridgait/modelfile/model_file.h"
#include "hybridgait/sim/simulator.h"
#include "simulator_stride.h"

#ifndef HYBRIDGAIT_GENERATED_COMPASS_GAIT  // a build without hybridgait-emit-cpp: no generated plugins
#define HYBRIDGAIT_GENERATED_COMPASS_GAIT ""
#define HYBRIDGAIT_GENERATED_BOUNDING_QUADRUPED ""
#endif

namespace hybridgait {
namespace {

std::string FilePath(const std::string& name) {
  return std::string(HYBRIDGAIT_SOURCE_DIR) + "/models/files/" + name + ".toml";
}

enum class Kind { kBuiltin, kFile, kGenerated };

std::string GeneratedPlugin(const std::string& name) {
  return name == "compass_gait" ? HYBRIDGAIT_GENERATED_COMPASS_GAIT : HYBRIDGAIT_GENERATED_BOUNDING_QUADRUPED;
}

std::unique_ptr<HybridModel> Make(const std::string& name, Kind kind) {
  if (kind == Kind::kBuiltin) return BuiltinModels().Create(name);
  if (kind == Kind::kFile) return modelfile::LoadModelFile(FilePath(name));
  static ModelRegistry plugins;  // the generated plugins, each loaded once
  return plugins.Create(LoadPlugin(GeneratedPlugin(name), &plugins).models.at(0));
}

// The default discrete state (the quadruped's: both legs in flight), or one unused entry.
Eigen::VectorXd Discrete(const HybridModel& m) {
  return m.nz() > 0 ? m.DefaultDiscreteState() : Eigen::VectorXd::Zero(1);
}

void FlowMap(benchmark::State& state, const std::string& name, Kind file) {
  const auto m = Make(name, file);
  const Eigen::VectorXd y = m->DefaultContinuousState(), p = m->DefaultParameters();
  const Eigen::VectorXd z = Discrete(*m);
  Eigen::VectorXd f(m->ny());
  for (auto _ : state) {
    m->FlowMap(0.0, y.data(), z.data(), p.data(), f.data());
    benchmark::DoNotOptimize(f.data());
    benchmark::ClobberMemory();
  }
}

void FlowJacobian(benchmark::State& state, const std::string& name, Kind file) {
  const auto m = Make(name, file);
  const Eigen::VectorXd y = m->DefaultContinuousState(), p = m->DefaultParameters();
  const Eigen::VectorXd z = Discrete(*m);
  Eigen::VectorXd f(m->ny());
  Eigen::MatrixXd jac(m->ny(), m->ny());
  for (auto _ : state) {
    m->FlowJacobian(0.0, y.data(), z.data(), p.data(), f.data(), jac.data());
    benchmark::DoNotOptimize(jac.data());
    benchmark::ClobberMemory();
  }
}

void Stride(benchmark::State& state, const std::string& name, Kind file, IntegratorMethod method) {
  const auto m = Make(name, file);
  SimulatorOptions options;
  options.method = method;
  Simulator sim(*m, options);
  bench::TimeSimulatorStride(state, sim, m->DefaultContinuousState(),
                             m->DefaultDiscreteState(), m->DefaultParameters());
}

void Load(benchmark::State& state, const std::string& name) {
  for (auto _ : state) {
    const auto m = modelfile::LoadModelFile(FilePath(name));
    benchmark::DoNotOptimize(m.get());
  }
}

}  // namespace
}  // namespace hybridgait

int main(int argc, char** argv) {
  using hybridgait::IntegratorMethod;
  using hybridgait::Kind;
  for (const std::string name : {"compass_gait", "passive_biped", "bounding_quadruped"}) {
    for (const Kind file : {Kind::kBuiltin, Kind::kFile, Kind::kGenerated}) {
      if (file == Kind::kGenerated && (name == "passive_biped" || hybridgait::GeneratedPlugin(name).empty())) continue;
      const std::string tag =
          name + "/" + (file == Kind::kBuiltin ? "builtin" : file == Kind::kFile ? "file" : "generated");
      benchmark::RegisterBenchmark(("FlowMap/" + tag).c_str(), hybridgait::FlowMap, name, file);
      benchmark::RegisterBenchmark(("FlowJacobian/" + tag).c_str(), hybridgait::FlowJacobian,
                                   name, file);
      for (const auto method : {IntegratorMethod::kAdams, IntegratorMethod::kDopri5}) {
        benchmark::RegisterBenchmark(
            ("Stride/" + tag + "/" + hybridgait::ToString(method)).c_str(), hybridgait::Stride,
            name, file, method)
            ->Unit(benchmark::kMicrosecond);
      }
    }
  }
  for (const std::string name : {"compass_gait", "passive_biped", "bounding_quadruped", "slip_runner"}) {
    benchmark::RegisterBenchmark(("Load/" + name).c_str(), hybridgait::Load, name)
        ->Unit(benchmark::kMicrosecond);
  }
  return hybridgait::bench::RunRegisteredBenchmarks(argc, argv);
}
