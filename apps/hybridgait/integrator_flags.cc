// --rtol, --atol, --t-max, --method: kept apart from common.cc because they need the sim layer.
#include "common.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait::cli {

void AddIntegratorFlags(CLI::App* app, IntegratorFlags* flags) {
  const SimulatorOptions defaults;
  AddNumberOption(app, option::kRtol, &flags->rtol, "default " + FormatNumber(defaults.rtol));
  AddNumberOption(app, option::kAtol, &flags->atol, "default " + FormatNumber(defaults.atol));
  AddNumberOption(app, option::kTMax, &flags->t_max, "default " + FormatNumber(defaults.t_max));
  app->add_option("--method", flags->method,
                  std::string("Integrator: adams (CVODE Adams, default), bdf (CVODE BDF) or "
                              "dopri5 (Dormand-Prince 5(4), fastest for cheap models)"))
      ->type_name("NAME");
}

SimulatorOptions ResolveIntegratorFlags(const IntegratorFlags& flags,
                                        const SimulatorOptions& base) {
  SimulatorOptions o = base;
  // Range checks by the option schema first, so that the message names the flag rather than the
  // SimulatorOptions field.
  o.rtol = OptionValue(option::kRtol, flags.rtol, o.rtol);
  o.atol = OptionValue(option::kAtol, flags.atol, o.atol);
  o.t_max = OptionValue(option::kTMax, flags.t_max, o.t_max);
  if (!flags.method.empty()) {
    bool known = false;
    for (const IntegratorMethod m :
         {IntegratorMethod::kAdams, IntegratorMethod::kBdf, IntegratorMethod::kDopri5}) {
      if (flags.method == ToString(m)) {
        o.method = m;
        known = true;
      }
    }
    if (!known) {
      throw UnknownName("unknown integrator '" + flags.method +
                        "' for --method; known: adams, bdf, dopri5");
    }
  }
  std::string why;
  Require(o.IsValid(&why), "invalid integrator options: " + why);
  return o;
}

}  // namespace hybridgait::cli
