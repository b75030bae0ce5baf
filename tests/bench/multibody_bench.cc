// Cost of the passive biped's exact flow Jacobian (ceres::Jet over the multibody layer) and of its
// jump map (floating-base impact), through the HybridModel interface as the library calls them.
// The right-hand side against a closed form, and whole strides against hand-written loops, are in
// stride_bench.cc (with the closed form in hand_models.h).
#include <memory>

#include <benchmark/benchmark.h>

#include "biped_states.h"
#include "passive_biped/passive_biped.h"

namespace {

using States = hybridgait::bench::BipedStates;

// Exact 4 x 4 flow Jacobian through the layer (T = ceres::Jet<double, 4>).
void BM_PassiveBipedFlowJacobianLayer(benchmark::State& state) {
  const std::unique_ptr<hybridgait::HybridModel> model = hybridgait::MakePassiveBiped();
  const Eigen::VectorXd p = model->DefaultParameters();
  const States s;
  double out[4], jac[16];
  int k = 0;
  for (auto _ : state) {
    model->FlowJacobian(0, s.y[k], nullptr, p.data(), out, jac);
    benchmark::DoNotOptimize(jac);
    k = (k + 1) % States::kCount;
  }
}
BENCHMARK(BM_PassiveBipedFlowJacobianLayer);

void BM_PassiveBipedJumpMapLayer(benchmark::State& state) {
  const std::unique_ptr<hybridgait::HybridModel> model = hybridgait::MakePassiveBiped();
  const Eigen::VectorXd p = model->DefaultParameters();
  const States s;
  double out[4];
  int k = 0;
  for (auto _ : state) {
    model->JumpMap(0, 0, s.y[k], nullptr, p.data(), out, nullptr);
    benchmark::DoNotOptimize(out);
    k = (k + 1) % States::kCount;
  }
}
BENCHMARK(BM_PassiveBipedJumpMapLayer);

}  // namespace

BENCHMARK_MAIN();
