// The validation of the cycle search's options (no Ceres here; the enums' names are in cycle.h).
#include <cmath>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/option_schema.h"
#include "hybridgait/cycles/cycle.h"

namespace hybridgait {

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
