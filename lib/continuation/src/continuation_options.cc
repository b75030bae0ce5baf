// Branch and BranchPoint accessors and
// ContinuationOptions::IsValid.
#include <algorithm>
#include <cmath>
#include <limits>

#include "hybridgait/continuation/continuation.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/core/option_schema.h"

namespace hybridgait {

double BranchPoint::MaxAbsMultiplier() const {
  if (!has_multipliers || multipliers.size() == 0) return std::numeric_limits<double>::quiet_NaN();
  return multipliers.cwiseAbs().maxCoeff();
}

int Branch::OutputIndex(const std::string& name) const {
  const auto it = std::find(output_names.begin(), output_names.end(), name);
  return it == output_names.end() ? -1 : static_cast<int>(it - output_names.begin());
}

namespace {

// Writes "option = value is out of range; valid: ..., fix: ..." into *why and returns false.
bool Violated(std::string* why, const std::string& option, double value, const std::string& range) {
  if (why != nullptr) {
    *why = "ContinuationOptions::" + option + " = " + NumberForMessage(value) +
           " is invalid; valid: " + range;
  }
  return false;
}

}  // namespace

bool ContinuationOptions::IsValid(std::string* why) const {
  if (!std::isfinite(target)) {
    return Violated(why, "target", target,
                    "a finite parameter value where the branch should end (set options.target)");
  }
  if (initial_direction < -1 || initial_direction > 1) {
    return Violated(why, "initial_direction", initial_direction,
                    "-1, 0 (towards the target) or +1");
  }
  if (!(min_step > 0) || !std::isfinite(min_step)) {
    return Violated(why, "min_step", min_step, "finite and > 0");
  }
  if (!(max_step >= min_step) || !std::isfinite(max_step)) {
    return Violated(why, "max_step", max_step,
                    ">= min_step = " + NumberForMessage(min_step) + " and finite");
  }
  if (!(initial_step >= min_step && initial_step <= max_step)) {
    return Violated(why, "initial_step", initial_step,
                    "in [min_step, max_step] = [" + NumberForMessage(min_step) + ", " +
                        NumberForMessage(max_step) + "]");
  }
  if (!(step_growth > 1) || !std::isfinite(step_growth)) {
    return Violated(why, "step_growth", step_growth, "finite and > 1");
  }
  if (!(step_shrink > 0 && step_shrink < 1)) {
    return Violated(why, "step_shrink", step_shrink, "in (0, 1)");
  }
  if (easy_iterations < 0) return Violated(why, "easy_iterations", easy_iterations, ">= 0");
  if (!(parameter_weight > 0) || !std::isfinite(parameter_weight)) {
    return Violated(why, "parameter_weight", parameter_weight, "finite and > 0");
  }
  if (!ValidOption(option::kMaxPoints, max_points, why)) return false;
  if (max_corrector_iterations < 1) {
    return Violated(why, "max_corrector_iterations", max_corrector_iterations, ">= 1");
  }
  if (!(residual_tolerance > 0) || !std::isfinite(residual_tolerance)) {
    return Violated(why, "residual_tolerance", residual_tolerance, "finite and > 0");
  }
  if (!(max_tangent_angle > 0 && max_tangent_angle <= M_PI)) {
    return Violated(why, "max_tangent_angle", max_tangent_angle, "in (0, pi] rad");
  }
  if (!(fd_step > 0 && fd_step < 1)) return Violated(why, "fd_step", fd_step, "in (0, 1)");
  if (!(bifurcation_tolerance > 0) || !std::isfinite(bifurcation_tolerance)) {
    return Violated(why, "bifurcation_tolerance", bifurcation_tolerance, "finite and > 0");
  }
  if (max_location_iterations < 1) {
    return Violated(why, "max_location_iterations", max_location_iterations, ">= 1");
  }
  if (!(complex_tolerance >= 0) || !std::isfinite(complex_tolerance)) {
    return Violated(why, "complex_tolerance", complex_tolerance, "finite and >= 0");
  }
  return true;
}

}  // namespace hybridgait
