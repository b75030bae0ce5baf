// --rtol, --atol, --t-max, --method: kept apart from common.cc because they need the sim layer.
#include "common.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/io/assignments.h"
#include "hybridgait/io/option_limits.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait::cli {

void AddIntegratorFlags(CLI::App* app, IntegratorFlags* flags) {
  const SimulatorOptions defaults;
  app->add_option(
         "--rtol", flags->rtol,
         "Relative tolerance of the integrator, " + FormatNumber(option_limits::kRtolMin) +
             " to " + FormatNumber(option_limits::kRtolMax) + " (default " +
             FormatNumber(defaults.rtol) + ")")
      ->type_name("X");
  app->add_option(
         "--atol", flags->atol,
         "Absolute tolerance of the integrator, " + FormatNumber(option_limits::kAtolMin) +
             " to " + FormatNumber(option_limits::kAtolMax) + " (default " +
             FormatNumber(defaults.atol) + ")")
      ->type_name("X");
  app->add_option("--t-max", flags->t_max,
                  "Longest stride [model time], at most " +
                      FormatNumber(option_limits::kTMaxMax) + " (default " +
                      FormatNumber(defaults.t_max) + ")")
      ->type_name("X");
  app->add_option("--method", flags->method,
                  std::string("Integrator: adams (CVODE Adams, default), bdf (CVODE BDF) or "
                              "dopri5 (Dormand-Prince 5(4), fastest for cheap models)"))
      ->type_name("NAME");
}

SimulatorOptions ResolveIntegratorFlags(const IntegratorFlags& flags,
                                        const SimulatorOptions& base) {
  SimulatorOptions o = base;
  if (!flags.rtol.empty()) o.rtol = ParseFiniteNumber(flags.rtol, "--rtol", "1e-10");
  if (!flags.atol.empty()) o.atol = ParseFiniteNumber(flags.atol, "--atol", "1e-12");
  if (!flags.t_max.empty()) o.t_max = ParseFiniteNumber(flags.t_max, "--t-max", "10");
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
  // Our own range checks first, so that the message names the flag rather than the option field.
  using namespace option_limits;
  Require(o.rtol >= kRtolMin && o.rtol <= kRtolMax,
          "invalid value '" + flags.rtol + "' for --rtol: must lie in [" +
              NumberForMessage(kRtolMin) + ", " + NumberForMessage(kRtolMax) +
              "]; give a relative tolerance such as 1e-10");
  Require(o.atol >= kAtolMin && o.atol <= kAtolMax,
          "invalid value '" + flags.atol + "' for --atol: must lie in [" +
              NumberForMessage(kAtolMin) + ", " + NumberForMessage(kAtolMax) +
              "]; give an absolute tolerance such as 1e-12");
  Require(o.t_max > 0 && o.t_max <= kTMaxMax,
          "invalid value '" + flags.t_max + "' for --t-max: must be positive and at most " +
              NumberForMessage(kTMaxMax) + "; give the longest stride time such as 10");
  std::string why;
  Require(o.IsValid(&why), "invalid integrator options: " + why);
  return o;
}

}  // namespace hybridgait::cli
