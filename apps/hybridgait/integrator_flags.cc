// --rtol, --atol, --t-max: kept apart from common.cc because they need the sim layer.
#include "common.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/io/assignments.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait::cli {

void AddIntegratorFlags(CLI::App* app, IntegratorFlags* flags) {
  const SimulatorOptions defaults;
  app->add_option(
         "--rtol", flags->rtol,
         "Relative tolerance of the integrator (default " + FormatNumber(defaults.rtol) + ")")
      ->type_name("X");
  app->add_option(
         "--atol", flags->atol,
         "Absolute tolerance of the integrator (default " + FormatNumber(defaults.atol) + ")")
      ->type_name("X");
  app->add_option("--t-max", flags->t_max,
                  "Longest stride [model time] (default " + FormatNumber(defaults.t_max) + ")")
      ->type_name("X");
}

SimulatorOptions ResolveIntegratorFlags(const IntegratorFlags& flags,
                                        const SimulatorOptions& base) {
  SimulatorOptions o = base;
  if (!flags.rtol.empty()) o.rtol = ParseFiniteNumber(flags.rtol, "--rtol", "1e-10");
  if (!flags.atol.empty()) o.atol = ParseFiniteNumber(flags.atol, "--atol", "1e-12");
  if (!flags.t_max.empty()) o.t_max = ParseFiniteNumber(flags.t_max, "--t-max", "10");
  // Our own range checks first, so that the message names the flag rather than the option field.
  Require(o.rtol > 0 && o.rtol < 1, "invalid value '" + flags.rtol +
                                        "' for --rtol: must lie in (0, 1); give a relative "
                                        "tolerance such as 1e-10");
  Require(o.atol > 0, "invalid value '" + flags.atol +
                          "' for --atol: must be positive; give an "
                          "absolute tolerance such as 1e-12");
  Require(o.t_max > 0, "invalid value '" + flags.t_max +
                           "' for --t-max: must be positive; give "
                           "the longest stride time such as 10");
  std::string why;
  Require(o.IsValid(&why), "invalid integrator options: " + why);
  return o;
}

}  // namespace hybridgait::cli
