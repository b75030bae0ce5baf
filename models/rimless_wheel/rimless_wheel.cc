#include "rimless_wheel/rimless_wheel.h"

#include <cmath>
#include <limits>
#include <string>

#include "hybridgait/core/errors.h"

namespace hybridgait {
namespace {

constexpr double kHalfPi = 1.5707963267948966;
constexpr double kInf = std::numeric_limits<double>::infinity();

double DefaultRate() {
  const double p[] = {RimlessWheel::kDefaultSlope, RimlessWheel::kDefaultAlpha,
                      RimlessWheel::kDefaultG, RimlessWheel::kDefaultL, RimlessWheel::kDefaultM};
  return RimlessWheelFixedPoint(p);
}

}  // namespace

RimlessWheel::RimlessWheel()
    : ModelImpl(
          "rimless_wheel",
          "rimless wheel (McGeer 1990, Coleman et al. 1997): hub mass on massless spokes rolling "
          "down a slope; closed-form return map",
          Layout("continuous state",
                 {{"theta", "rad", kDefaultSlope - kDefaultAlpha,
                   "stance spoke's angle from the vertical, increasing downhill"},
                  {"dtheta", "rad/s", DefaultRate(), "stance spoke's angular rate"}}),
          Layout("discrete state", {}),
          Layout("parameter",
                 {{"slope", "rad", kDefaultSlope, "ground slope (gamma), positive downhill"},
                  Bounded({"alpha", "rad", kDefaultAlpha,
                           "half the angle between spokes (pi/8: 8 spokes)"},
                          0, kHalfPi, true, true),
                  Bounded({"g", "m/s^2", kDefaultG, "gravitational acceleration"}, 0, kInf, true),
                  Bounded({"l", "m", kDefaultL, "spoke length"}, 0, kInf, true),
                  Bounded({"m", "kg", kDefaultM, "hub mass"}, 0, kInf, true)}),
          {{"touchdown", Direction::kRising, 0,
            "next spoke hits the slope: theta rises through slope + alpha; plastic collision, the "
            "stride ends"}},
          SectionSpec{{"dtheta"},
                      {"dtheta"},
                      {"theta"},
                      "just after touchdown: theta = slope - alpha"},
          WalkerOutputs("m", "m/s")) {}

std::optional<double> RimlessWheel::MechanicalEnergy(const double* y, const double* /*z*/,
                                                     const double* p) const {
  const double m = p[kM], l = p[kL];
  return m * p[kG] * l * std::cos(y[kTheta]) + 0.5 * m * l * l * y[kDTheta] * y[kDTheta];
}

double RimlessWheel::StrideLength(const double* /*y_minus*/,
                                                 const double* /*z_minus*/,
                                                 const double* p) const {
  return 2.0 * p[kL] * std::sin(p[RimlessWheel::kAlpha]);
}

// Energy is conserved from theta = slope - alpha to slope + alpha:
// dtheta_minus^2 = dtheta_plus^2 + 2 (g/l) (cos(slope - alpha) - cos(slope + alpha))
//               = dtheta_plus^2 + 4 (g/l) sin(alpha) sin(slope);
// then the collision multiplies the rate by cos(2 alpha).
double RimlessWheelReturnMap(double dtheta_plus, const double* p) {
  using W = RimlessWheel;
  const double gl = p[W::kG] / p[W::kL];
  return std::cos(2.0 * p[W::kAlpha]) *
         std::sqrt(dtheta_plus * dtheta_plus +
                   4.0 * gl * std::sin(p[W::kAlpha]) * std::sin(p[W::kSlope]));
}

// omega = cos(2a) sqrt(omega^2 + c) with c = 4 (g/l) sin(a) sin(slope) gives
// omega^2 (1 - cos^2 2a) = cos^2(2a) c, omega = cot(2a) sqrt(c).
double RimlessWheelFixedPoint(const double* p) {
  using W = RimlessWheel;
  const double a = p[W::kAlpha];
  const double c = 4.0 * (p[W::kG] / p[W::kL]) * std::sin(a) * std::sin(p[W::kSlope]);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!(c > 0) || !(a < 0.5 * kHalfPi)) return nan;
  const double omega = std::sqrt(c) / std::tan(2.0 * a);
  return RimlessWheelRollsOver(omega, p) ? omega : nan;
}

// d/dw [cos(2a) sqrt(w^2 + c)] = cos(2a) w / sqrt(w^2 + c); at the fixed point
// sqrt(w^2 + c) = w / cos(2a), so the derivative is cos^2(2a).
double RimlessWheelMultiplier(const double* p) {
  const double c2 = std::cos(2.0 * p[RimlessWheel::kAlpha]);
  return c2 * c2;
}

bool RimlessWheelRollsOver(double dtheta_plus, const double* p) {
  using W = RimlessWheel;
  const double start = p[W::kSlope] - p[W::kAlpha];
  if (start >= 0) return dtheta_plus > 0;  // already past the top: gravity helps all the way
  return dtheta_plus >
         std::sqrt(2.0 * (p[W::kG] / p[W::kL]) * (1.0 - std::cos(start)));
}

std::unique_ptr<HybridModel> MakeRimlessWheel() { return std::make_unique<RimlessWheel>(); }

}  // namespace hybridgait
