// The names of the cycle search's enumerations and the validation of its options (no Ceres here).
#include <cmath>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/option_schema.h"
#include "hybridgait/cycles/cycle.h"

namespace hybridgait {

const char* ToString(TrustRegionStrategy s) {
  switch (s) {
    case TrustRegionStrategy::kLevenbergMarquardt:
      return "lm";
    case TrustRegionStrategy::kDogleg:
      return "dogleg";
  }
  return "unknown";
}

const char* ToString(CycleJacobian j) {
  switch (j) {
    case CycleJacobian::kCentralDifference:
      return "central_difference";
    case CycleJacobian::kExact:
      return "exact";
  }
  return "unknown";
}

const char* ToString(CycleStatus s) {
  switch (s) {
    case CycleStatus::kConverged:
      return "converged";
    case CycleStatus::kFellFromGuess:
      return "fell_from_guess";
    case CycleStatus::kStrideFailed:
      return "stride_failed";
    case CycleStatus::kSingularJacobian:
      return "singular_jacobian";
    case CycleStatus::kMaxIterations:
      return "max_iterations";
    case CycleStatus::kNoConvergence:
      return "no_convergence";
  }
  return "unknown";
}

bool CycleOptions::IsValid(std::string* why) const {
  std::string reason;
  std::string sub;
  if (!stride_map.IsValid(&sub)) {
    reason = "stride_map: " + sub;
  } else if (!floquet.IsValid(&sub)) {
    reason = "floquet: " + sub;
  } else if (!(jacobian_relative_step > 0 && jacobian_relative_step <= 1e-2)) {
    reason = "jacobian_relative_step = " + NumberForMessage(jacobian_relative_step, 3) +
             " is out of range (0, 1e-2]; 1e-6 is best at rtol 1e-10";
  } else if (!option::kMaxIterations.Accepts(max_iterations)) {
    reason = "max_iterations = " + std::to_string(max_iterations) + " " +
             option::kMaxIterations.RangeText();
  } else if (!(residual_tolerance > 0 && std::isfinite(residual_tolerance))) {
    reason = "residual_tolerance = " + NumberForMessage(residual_tolerance, 3) +
             " must be finite and > 0 (e.g. 1e-9 at rtol 1e-10)";
  } else if (!(singular_tolerance >= 0 && singular_tolerance < 1)) {
    reason = "singular_tolerance = " + NumberForMessage(singular_tolerance, 3) +
             " is out of range [0, 1)";
  } else {
    for (const ExtraEquation& e : extra_equations) {
      if (!std::isfinite(e.target)) {
        reason = "extra equation " + e.output + " has a non-finite target; give a finite value";
        break;
      }
    }
    if (reason.empty()) return true;
  }
  if (why) *why = reason;
  return false;
}

}  // namespace hybridgait
