// simplest_walker: Garcia's simplest walking model, a point-mass hip on two massless legs with
// point feet walking passively down a slope (M. Garcia, A. Chatterjee, A. Ruina, M. Coleman, "The
// Simplest Walking Model: Stability, Complexity, and Scaling", ASME J. Biomech. Eng. 120:281-288,
// 1998; equations and conventions: README.md beside this file).
//
// Units are normalized: leg length l = 1, gravity g = 1, hip mass M = 1, time in sqrt(l/g).
// Continuous states, in this order: theta (stance-leg angle from the slope normal, > 0 just after
// heelstrike), dtheta, phi (angle from stance leg to swing leg), dphi. No discrete states.
// Parameter: slope (gamma) [rad], positive downhill, default 0.009.
// One event, heelstrike: phi - 2 theta rises through zero while theta < 0; it ends the stride.
// Poincare section: just after heelstrike, where phi = 2 theta and dphi = (1 - cos 2 theta) dtheta;
// free = periodic = {theta, dtheta}, dependent = {phi, dphi}.
#pragma once

#include <cmath>
#include <memory>
#include <optional>

#include "hybridgait/core/model_impl.h"

namespace hybridgait {

class SimplestWalker final : public ModelImpl<SimplestWalker, 4, 1> {
 public:
  enum State : int { kTheta = 0, kDTheta = 1, kPhi = 2, kDPhi = 3 };
  enum Parameter : int { kSlope = 0 };
  enum Event : int { kHeelstrike = 0 };

  // Garcia et al. 1998, slope 0.009: the long-period (stable) gait just after heelstrike ...
  static constexpr double kDefaultSlope = 0.009;
  static constexpr double kStableTheta = 0.20031090049483;
  static constexpr double kStableDTheta = -0.19983247291764;
  // ... and the short-period (unstable) gait.
  static constexpr double kUnstableTheta = 0.19393736960624;
  static constexpr double kUnstableDTheta = -0.20386692731962;

  SimplestWalker();

  // Garcia et al. 1998, eq. (9) with beta -> 0 (the swing foot's mass vanishes).
  template <typename T>
  void Flow(double /*t*/, const T* y, const double* /*z*/, const double* p, T* dydt) const {
    using std::cos;
    using std::sin;
    const T s = sin(y[kTheta] - p[kSlope]);
    const T c = cos(y[kTheta] - p[kSlope]);
    const T sin_phi = sin(y[kPhi]);
    dydt[kTheta] = y[kDTheta];
    dydt[kDTheta] = s;
    dydt[kPhi] = y[kDPhi];
    dydt[kDPhi] = s + y[kDTheta] * y[kDTheta] * sin_phi - c * sin_phi;
  }

  // Heelstrike guard phi - 2 theta: zero whenever the swing foot is on the ground.
  template <typename T>
  void Guards(double /*t*/, const T* y, const double* /*z*/, const double* /*p*/, T* g) const {
    g[kHeelstrike] = y[kPhi] - 2.0 * y[kTheta];
  }

  // Only once the stance leg has passed the slope normal: the guard's mid-swing crossing (foot
  // scuffing, which the paper ignores) happens with theta > 0 and never counts.
  bool Active(int /*event*/, double /*t*/, const double* y, const double* /*z*/,
              const double* /*p*/) const {
    return y[kTheta] < 0;
  }

  // Garcia et al. 1998, eq. (10): legs swap, angular momentum about the new contact is conserved.
  template <typename T>
  bool Jump(int /*event*/, double /*t*/, const T* y, const double* /*z*/, const double* /*p*/,
            T* y_plus, double* /*z_plus*/) const {
    using std::cos;
    const T c2 = cos(2.0 * y[kTheta]);
    y_plus[kTheta] = -y[kTheta];
    y_plus[kDTheta] = c2 * y[kDTheta];
    y_plus[kPhi] = -2.0 * y[kTheta];
    y_plus[kDPhi] = c2 * (1.0 - c2) * y[kDTheta];
    return true;
  }

  // The section's dependent coordinates: phi = 2 theta, dphi = (1 - cos 2 theta) dtheta.
  template <typename T>
  void Complete(const T* y, const double* /*z*/, const double* /*p*/, T* y_out) const {
    using std::cos;
    y_out[kTheta] = y[kTheta];
    y_out[kDTheta] = y[kDTheta];
    y_out[kPhi] = 2.0 * y[kTheta];
    y_out[kDPhi] = (1.0 - cos(2.0 * y[kTheta])) * y[kDTheta];
  }

  // 1/2 dtheta^2 + cos(theta - slope): the hip's energy in units of M g l (the legs are massless),
  // conserved by the flow and lost at heelstrike.
  std::optional<double> MechanicalEnergy(const double* y, const double* z,
                                         const double* p) const override;
  // Distance between the feet at heelstrike, 2 sin|theta_minus| (leg length 1).
  double StrideLength(const double* y_minus, const double* z_minus, const double* p) const;
  void StrideOutputs(const StrideEnds& s, double* values) const override {
    values[1] = StrideLength(s.y_minus, s.z_minus, s.p);
  }
};

// A new simplest_walker model (registered in BuiltinModels() under that name).
std::unique_ptr<HybridModel> MakeSimplestWalker();

}  // namespace hybridgait
