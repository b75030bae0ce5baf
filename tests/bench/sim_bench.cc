// One simplest-walker stride (post-heelstrike state to the next heelstrike, rtol 1e-10, atol
// 1e-12, CVODE Adams + fixed point) through hybridgait::Simulator, against a bare CVODE loop written
// here with the same model code and options: the wrapper's cost is the ratio of the two.
#include <cmath>
#include <cstring>

#include <benchmark/benchmark.h>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "builtin_models.h"
#include "hybridgait/sim/simulator.h"
#include "simulator_stride.h"

namespace {

using hybridgait::HybridModel;

struct Walker {
  std::unique_ptr<HybridModel> model = hybridgait::BuiltinModels().Create("simplest_walker");
  Eigen::VectorXd y0 = model->DefaultContinuousState();
  Eigen::VectorXd z0 = model->DefaultDiscreteState();
  Eigen::VectorXd p = model->DefaultParameters();
};

void BM_SimulatorStride(benchmark::State& state) {
  Walker w;
  hybridgait::SimulatorOptions options;
  options.method = static_cast<hybridgait::IntegratorMethod>(state.range(0));
  state.SetLabel(hybridgait::ToString(options.method));
  hybridgait::Simulator sim(*w.model, options);
  const hybridgait::SimulationResult r =
      hybridgait::bench::TimeSimulatorStride(state, sim, w.y0, w.z0, w.p);
  // Distance from the published fixed point after one stride: the accuracy bought.
  state.counters["err"] = (r.y_final - w.y0).head(2).norm();
}
BENCHMARK(BM_SimulatorStride)
    ->Arg(static_cast<int>(hybridgait::IntegratorMethod::kAdams))
    ->Arg(static_cast<int>(hybridgait::IntegratorMethod::kDopri5))
    ->Arg(static_cast<int>(hybridgait::IntegratorMethod::kBdf));

// The bare loop: CVODE memory made once, CVodeReInit per stride, the event function armed by the
// model's own activity test, the model's jump map at the root.
struct Bare {
  const HybridModel* model;
  const double* z;
  const double* p;
  static int Rhs(double t, N_Vector y, N_Vector ydot, void* user) {
    auto* b = static_cast<Bare*>(user);
    b->model->FlowMap(t, N_VGetArrayPointer(y), b->z, b->p, N_VGetArrayPointer(ydot));
    return 0;
  }
  static int Root(double t, N_Vector y, double* g, void* user) {
    auto* b = static_cast<Bare*>(user);
    const double* yy = N_VGetArrayPointer(y);
    b->model->EventFunctions(t, yy, b->z, b->p, g);
    if (!b->model->EventActive(0, t, yy, b->z, b->p)) g[0] = -1.0;
    return 0;
  }
};

void BM_BareCvodeStride(benchmark::State& state) {
  Walker w;
  const int n = w.model->ny();
  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(n, ctx);
  std::memcpy(N_VGetArrayPointer(y), w.y0.data(), sizeof(double) * static_cast<size_t>(n));
  Bare bare{w.model.get(), w.z0.data(), w.p.data()};
  void* mem = CVodeCreate(CV_ADAMS, ctx);
  CVodeInit(mem, &Bare::Rhs, 0.0, y);
  CVodeSetUserData(mem, &bare);
  CVodeSStolerances(mem, 1e-10, 1e-12);
  SUNNonlinearSolver nls = SUNNonlinSol_FixedPoint(y, 0, ctx);
  CVodeSetNonlinearSolver(mem, nls);
  CVodeRootInit(mem, 1, &Bare::Root);
  int dir = 1;
  CVodeSetRootDirection(mem, &dir);
  CVodeSetNoInactiveRootWarn(mem);
  Eigen::VectorXd y_plus(n), z_plus(w.model->nz());
  double t = 0;
  long steps = 0;
  for (auto _ : state) {
    std::memcpy(N_VGetArrayPointer(y), w.y0.data(), sizeof(double) * static_cast<size_t>(n));
    CVodeReInit(mem, 0.0, y);
    CVodeSetStopTime(mem, 10.0);
    const int flag = CVode(mem, 10.0, y, &t, CV_NORMAL);
    if (flag != CV_ROOT_RETURN) {
      state.SkipWithError("bare CVODE loop found no heelstrike");
      break;
    }
    w.model->JumpMap(0, t, N_VGetArrayPointer(y), w.z0.data(), w.p.data(), y_plus.data(),
                     z_plus.data());
    benchmark::DoNotOptimize(y_plus.data());
  }
  CVodeGetNumSteps(mem, &steps);
  state.counters["steps"] = static_cast<double>(steps);
  CVodeFree(&mem);
  SUNNonlinSolFree(nls);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
}
BENCHMARK(BM_BareCvodeStride);

}  // namespace

BENCHMARK_MAIN();
