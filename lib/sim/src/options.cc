#include <cmath>
#include <string>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/option_schema.h"
#include "hybridgait/sim/simulator.h"

namespace hybridgait {

namespace {

// "Violated constraint" messages in the style of Ceres' Solver::Options::IsValid.
bool Fail(std::string* why, const std::string& message) {
  if (why != nullptr) *why = message;
  return false;
}

}  // namespace

bool SimulatorOptions::IsValid(std::string* why) const {
  // The ranges users give on the command line and in studies (hybridgait/core/option_schema.h).
  if (!ValidOption(option::kRtol, rtol, why)) return false;
  if (!ValidOption(option::kAtol, atol, why)) return false;
  if (!(std::isfinite(max_step) && max_step >= 0)) {
    return Fail(why, "max_step = " + NumberForMessage(max_step) + " is invalid; use 0 for no limit or a "
                     "positive step");
  }
  if (!ValidOption(option::kTMax, t_max, why)) return false;
  if (!ValidOption(option::kMaxEvents, max_events, why)) return false;
  if (max_steps < 1) {
    return Fail(why, "max_steps = " + std::to_string(max_steps) + " is invalid; it must be >= 1");
  }
  if (!(std::isfinite(output_interval) && output_interval >= 0)) {
    return Fail(why, "output_interval = " + NumberForMessage(output_interval) +
                         " is invalid; use 0 for no samples or a positive interval");
  }
  if (!(std::isfinite(simultaneous_time_tol) && simultaneous_time_tol >= 0)) {
    return Fail(why, "simultaneous_time_tol = " + NumberForMessage(simultaneous_time_tol) +
                         " is invalid; it must be >= 0");
  }
  if (!(std::isfinite(guard_tol) && guard_tol >= 0)) {
    return Fail(why, "guard_tol = " + NumberForMessage(guard_tol) + " is invalid; it must be >= 0");
  }
  if (chatter_events < 2) {
    return Fail(why, "chatter_events = " + std::to_string(chatter_events) +
                         " is invalid; it must be >= 2");
  }
  if (!(std::isfinite(chatter_window) && chatter_window >= 0)) {
    return Fail(why, "chatter_window = " + NumberForMessage(chatter_window) + " is invalid; it must be >= 0");
  }
  return true;
}

}  // namespace hybridgait
