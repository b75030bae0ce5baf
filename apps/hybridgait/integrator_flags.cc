// --rtol, --atol, --t-max, --method: kept apart from common.cc because they need the sim layer
// (their values are resolved by hybridgait::ResolveIntegratorFlags, hybridgait/jobs/model_inputs.h).
#include "common.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait::cli {

void AddIntegratorFlags(CLI::App* app, IntegratorFlags* flags) {
  const SimulatorOptions defaults;
  AddNumberOption(app, option::kRtol, &flags->rtol, "default " + FormatNumber(defaults.rtol));
  AddNumberOption(app, option::kAtol, &flags->atol, "default " + FormatNumber(defaults.atol));
  AddNumberOption(app, option::kTMax, &flags->t_max, "default " + FormatNumber(defaults.t_max));
  AddChoiceOption(app, "--method", &flags->method, kIntegratorMethods,
                  "Integrator: adams (CVODE Adams, default), bdf (CVODE BDF) or dopri5 "
                  "(Dormand-Prince 5(4), fastest for cheap models)");
}

}  // namespace hybridgait::cli
