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

const char* ToString(Shooting s) {
  switch (s) {
    case Shooting::kSingle:
      return "single";
    case Shooting::kMultiple:
      return "multiple";
  }
  return "unknown";
}

Shooting ParseShooting(std::string_view name) {
  if (name == "single") return Shooting::kSingle;
  if (name == "multiple") return Shooting::kMultiple;
  throw UnknownName("unknown shooting '" + std::string(name) + "'; known: single, multiple");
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
  const auto fail = [why](const std::string& reason) {
    if (why != nullptr) *why = reason;
    return false;
  };
  std::string sub;
  if (!stride_map.IsValid(&sub)) return fail("stride_map: " + sub);
  if (!floquet.IsValid(&sub)) return fail("floquet: " + sub);
  if (!(jacobian_relative_step > 0 && jacobian_relative_step <= 1e-2)) {
    return fail("jacobian_relative_step = " + NumberForMessage(jacobian_relative_step, 3) +
                " is out of range (0, 1e-2]; 1e-6 is best at rtol 1e-10");
  }
  // The ranges of find-cycle's options (hybridgait/core/option_schema.h).
  if (!ValidOption(option::kMaxIterations, max_iterations, why)) return false;
  if (!ValidOption(option::kResidualTolerance, residual_tolerance, why)) return false;
  if (!(singular_tolerance >= 0 && singular_tolerance < 1)) {
    return fail("singular_tolerance = " + NumberForMessage(singular_tolerance, 3) +
                " is out of range [0, 1)");
  }
  if (shooting == Shooting::kSingle && !(segments == 0 || segments == 1)) {
    return fail("segments = " + std::to_string(segments) +
                " needs multiple shooting; set shooting to multiple or leave segments at 0");
  }
  if (segments != 0 && !ValidOption(option::kSegments, segments, why)) return false;
  if (segments > 0 && stride_map.strides % segments != 0) {
    return fail(std::to_string(segments) + " segments do not divide the " +
                std::to_string(stride_map.strides) +
                " strides of the map (segments are whole strides); give a number of strides "
                "that is a multiple of segments");
  }
  for (const ExtraEquation& e : extra_equations) {
    if (!std::isfinite(e.target)) {
      return fail("extra equation " + e.output + " has a non-finite target; give a finite value");
    }
  }
  return true;
}

}  // namespace hybridgait
