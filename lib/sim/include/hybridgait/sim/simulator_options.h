// The options of a simulation and its work counters: what the simulator (simulator.h) and the
// integrators under it (integrator.h) share, so that the integrator interface does not depend on
// the simulator.
#pragma once

#include <string>

#include "hybridgait/core/declare_name_table.h"
#include "hybridgait/core/option_schema.h"

namespace hybridgait {

namespace option {
// The user-given options of this layer: the integrator options users give (every simulating
// subcommand; [integrator] in studies) and simulate's event budget and sampling (OptionSpec:
// hybridgait/core/option_schema.h; the command line, the study reader and IsValid check them).
inline constexpr OptionSpec kRtol{"rtol", OptionType::kReal, 1e-14, 1e-3, false, "1e-10",
                                  "a relative tolerance",
                                  "Relative tolerance of the integrator"};
inline constexpr OptionSpec kAtol{"atol", OptionType::kReal, 1e-20, 1e-3, false, "1e-12",
                                  "an absolute tolerance",
                                  "Absolute tolerance of the integrator"};
inline constexpr OptionSpec kTMax{"t_max", OptionType::kReal, 0, 1e6, true, "10",
                                  "the longest stride time", "Longest stride [model time]"};
inline constexpr OptionSpec kMaxEvents{"max_events", OptionType::kInteger, 1, kIntMax, false,
                                       "100", "a number of events",
                                       "Most events (impacts and transitions) before stopping"};
inline constexpr OptionSpec kOutputInterval{"output_interval", OptionType::kReal, 0, kInf, true,
                                            "0.01", "a sampling interval",
                                            "Sampling interval of --out [model time]"};
}  // namespace option

enum class IntegratorMethod {
  kAdams,  // CVODE Adams-Moulton with the fixed-point nonlinear solver (non-stiff; default)
  kBdf,    // CVODE BDF with Newton and a dense linear solver (stiff models)
  kDopri5,  // explicit Dormand-Prince 5(4) with dense output (non-stiff, cheap right-hand sides)
};
inline constexpr NamedValue<IntegratorMethod> kIntegratorMethodNames[] = {
    {IntegratorMethod::kAdams, "adams"},
    {IntegratorMethod::kBdf, "bdf"},
    {IntegratorMethod::kDopri5, "dopri5"},
};
HYBRIDGAIT_NAME_TABLE(IntegratorMethod, kIntegratorMethods, "integrator", kIntegratorMethodNames);

// What to do with an event that becomes active with its function already past zero.
enum class ArmedPastPolicy {
  kWait,  // keep it disarmed until its function returns to the pre-crossing side; count it
  kStop,  // stop the simulation with SimulationStatus::kGuardArmedPast
};

struct SimulatorOptions {
  double rtol = 1e-10;  // relative tolerance of the integrator
  double atol = 1e-12;  // absolute tolerance, in the units of each state
  double max_step = 0;  // largest step [model time]; 0: no limit
  double t_max = 10;    // longest stride [model time], from the start of the stride
  int max_events = 10000;  // most events over one simulation
  long max_steps = 1000000;  // most integrator steps in one stride (over all its events)
  IntegratorMethod method = IntegratorMethod::kAdams;
  // > 0: record samples every output_interval [model time] from CVODE's dense output, plus the
  // states just before and just after each event. 0: no samples.
  double output_interval = 0;
  // Events closer in time than this [model time] count as simultaneous.
  double simultaneous_time_tol = 1e-9;
  // |g| at most this counts as "on the guard": an event function this close to zero at a restart is
  // not an event until it moves away; one that is active and past zero by more than this at the
  // moment it becomes active is "armed past" (kGuardArmedPast). In the units of the event function.
  double guard_tol = 1e-9;
  ArmedPastPolicy armed_past = ArmedPastPolicy::kWait;
  // Chatter (Zeno) detection: chatter_events consecutive events within chatter_window [model time].
  // It must trigger before the flights between events fall below what the tolerances resolve (a
  // bouncing ball's apex below atol): at the defaults, a ball with restitution 0.5 is stopped about
  // 19 bounces in, 3 before CVODE would lose the next impact.
  int chatter_events = 5;
  double chatter_window = 1e-4;

  // True if every option is in range; otherwise false and *why names the option, its value, the
  // valid range and the fix.
  bool IsValid(std::string* why) const;
};

struct SimulationCounters {
  long steps = 0;        // integrator steps
  long rhs_evals = 0;    // flow-map evaluations by the integrator
  long root_evals = 0;   // event-function evaluations by the integrator
  long events = 0;       // events applied
  long restarts = 0;     // integrator restarts (CVodeReInit)
  long armed_past = 0;   // events armed past their guard and held until they returned (scuffing)
};

}  // namespace hybridgait
