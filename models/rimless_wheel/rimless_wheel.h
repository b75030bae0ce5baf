// rimless_wheel: a point mass m at the hub of massless spokes of length l, spaced 2 alpha apart,
// rolling down a slope (T. McGeer 1990; M. J. Coleman, A. Chatterjee, A. Ruina 1997; R. Tedrake,
// "Underactuated Robotics", ch. "Simple Models of Walking and Running"; equations
// and conventions: README.md beside this file).
//
// SI units. Continuous states, in this order: theta (stance spoke's angle from the vertical [rad],
// increasing as the wheel rolls downhill), dtheta [rad/s]. No discrete states.
// Parameters, in this order: slope [rad] (positive downhill), alpha [rad] (half the angle between
// spokes, in (0, pi/2)), g [m/s^2], l [m], m [kg]; defaults 0.08, pi/8, 9.8, 1, 1.
// One event, touchdown: theta rises through slope + alpha; the next spoke lands in a plastic
// collision and the stride ends. Poincare section: just after touchdown, where theta = slope - alpha;
// free = periodic = {dtheta}, dependent = {theta}.
// The return map and its fixed point are known in closed form (RimlessWheelReturnMap below).
#pragma once

#include <cmath>
#include <memory>
#include <optional>

#include "hybridgait/core/model_impl.h"

namespace hybridgait {

class RimlessWheel final : public ModelImpl<RimlessWheel, 2, 1> {
 public:
  enum State : int { kTheta = 0, kDTheta = 1 };
  enum Parameter : int { kSlope = 0, kAlpha = 1, kG = 2, kL = 3, kM = 4 };
  enum Event : int { kTouchdown = 0 };

  static constexpr double kDefaultSlope = 0.08;
  static constexpr double kDefaultAlpha = 0.39269908169872414;  // pi / 8
  static constexpr double kDefaultG = 9.8;
  static constexpr double kDefaultL = 1.0;
  static constexpr double kDefaultM = 1.0;

  RimlessWheel();

  // Rejects non-finite values, alpha outside (0, pi/2), and non-positive g, l or m.

  // Inverted pendulum about the stance foot: theta'' = (g/l) sin(theta).
  template <typename T>
  void Flow(double /*t*/, const T* y, const double* /*z*/, const double* p, T* dydt) const {
    using std::sin;
    dydt[kTheta] = y[kDTheta];
    dydt[kDTheta] = (p[kG] / p[kL]) * sin(y[kTheta]);
  }

  // The next spoke touches the slope when the stance spoke reaches slope + alpha.
  template <typename T>
  void Guards(double /*t*/, const T* y, const double* /*z*/, const double* p, T* g) const {
    g[kTouchdown] = y[kTheta] - (p[kSlope] + p[kAlpha]);
  }

  bool Active(int /*event*/, double /*t*/, const double* /*y*/, const double* /*z*/,
              const double* /*p*/) const {
    return true;
  }

  // Plastic collision: angular momentum about the new contact point is conserved, which keeps
  // cos(2 alpha) of the rate (Coleman et al. 1997); the new stance spoke starts at slope - alpha.
  template <typename T>
  bool Jump(int /*event*/, double /*t*/, const T* y, const double* /*z*/, const double* p,
            T* y_plus, double* /*z_plus*/) const {
    y_plus[kTheta] = T(p[kSlope] - p[kAlpha]);
    y_plus[kDTheta] = std::cos(2.0 * p[kAlpha]) * y[kDTheta];
    return true;
  }

  // The section's dependent coordinate: theta = slope - alpha.
  template <typename T>
  void Complete(const T* y, const double* /*z*/, const double* p, T* y_out) const {
    y_out[kTheta] = T(p[kSlope] - p[kAlpha]);
    y_out[kDTheta] = y[kDTheta];
  }

  // m g l cos(theta) + 1/2 m l^2 dtheta^2 [J], height measured from the stance foot; conserved by
  // the flow.
  std::optional<double> MechanicalEnergy(const double* y, const double* z,
                                         const double* p) const override;
  // Distance between consecutive feet, 2 l sin(alpha) [m].
  double StrideLength(const double* y_minus, const double* z_minus, const double* p) const;
  void StrideOutputs(const StrideEnds& s, double* values) const override {
    values[1] = StrideLength(s.y_minus, s.z_minus, s.p);
  }
};

// Closed forms (Tedrake, "Underactuated Robotics", citing Coleman 1998). Arguments in the units of
// the model's parameters; p is the model's parameter array.
//
// Post-touchdown rate after one stride from post-touchdown rate dtheta_plus > 0, for a wheel that
// rolls over (see RimlessWheelRollsOver):
//   cos(2 alpha) sqrt(dtheta_plus^2 + 4 (g/l) sin(alpha) sin(slope)).
double RimlessWheelReturnMap(double dtheta_plus, const double* p);
// The rolling fixed point of the return map, cot(2 alpha) sqrt(4 (g/l) sin(alpha) sin(slope));
// NaN where there is no rolling gait: slope <= 0, alpha >= pi/4, or a fixed point too slow to roll
// over the top of the stance spoke (RimlessWheelRollsOver false).
double RimlessWheelFixedPoint(const double* p);
// d(return map)/d(dtheta_plus) at the fixed point: cos^2(2 alpha).
double RimlessWheelMultiplier(const double* p);
// True if from post-touchdown rate dtheta_plus the wheel passes over the top of the stance spoke
// (reaches theta = 0 with positive rate when it starts behind the vertical; a wheel that starts
// ahead of the vertical, slope > alpha, only needs dtheta_plus > 0):
// dtheta_plus > sqrt(2 (g/l) (1 - cos(slope - alpha))).
bool RimlessWheelRollsOver(double dtheta_plus, const double* p);

// A new rimless_wheel model (registered in BuiltinModels() under that name).
std::unique_ptr<HybridModel> MakeRimlessWheel();

}  // namespace hybridgait
