// bouncing_ball: a point mass falling under gravity onto a rigid floor with a coefficient of
// restitution e (Newton's impact law). The textbook hybrid system with closed-form event times
// and Zeno behaviour (for 0 < e < 1 the impacts accumulate at a finite time); it checks the
// simulator's event location, restarts and chatter detection (README.md beside this file).
//
// SI units. Continuous states, in this order: h (height above the floor [m]), v (upward velocity
// [m/s]). No discrete states. Parameters, in this order: g [m/s^2] (> 0, default 9.81), e (in
// [0, 1], default 0.8). One event, impact: h falls through zero, always active; v+ = -e v-, h+ = 0;
// every impact ends a "stride" (one bounce). Poincare section: just after impact, where h = 0;
// free = periodic = {v}, dependent = {h}. Default state h = 1, v = 0 (dropped from rest).
#pragma once

#include <memory>
#include <optional>

#include "hybridgait/core/model_impl.h"

namespace hybridgait {

class BouncingBall final : public ModelImpl<BouncingBall, 2, 1> {
 public:
  enum State : int { kH = 0, kV = 1 };
  enum Parameter : int { kG = 0, kE = 1 };
  enum Event : int { kImpact = 0 };

  static constexpr double kDefaultG = 9.81;
  static constexpr double kDefaultE = 0.8;

  BouncingBall();

  // Rejects non-finite values, g <= 0 and e outside [0, 1].

  template <typename T>
  void Flow(double /*t*/, const T* y, const double* /*z*/, const double* p, T* dydt) const {
    dydt[kH] = y[kV];
    dydt[kV] = T(-p[kG]);
  }

  template <typename T>
  void Guards(double /*t*/, const T* y, const double* /*z*/, const double* /*p*/, T* g) const {
    g[kImpact] = y[kH];
  }

  bool Active(int /*event*/, double /*t*/, const double* /*y*/, const double* /*z*/,
              const double* /*p*/) const {
    return true;
  }

  // Newton's impact law. h+ = 0 (rather than h-) puts the post-impact state exactly on the floor,
  // so round-off in the located impact never leaves the ball below it.
  template <typename T>
  bool Jump(int /*event*/, double /*t*/, const T* y, const double* /*z*/, const double* p,
            T* y_plus, double* /*z_plus*/) const {
    y_plus[kH] = T(0.0);
    y_plus[kV] = -p[kE] * y[kV];
    return true;
  }

  // The section's dependent coordinate: h = 0.
  template <typename T>
  void Complete(const T* y, const double* /*z*/, const double* /*p*/, T* y_out) const {
    y_out[kH] = T(0.0);
    y_out[kV] = y[kV];
  }

  // Energy per unit mass, g h + 1/2 v^2 [m^2/s^2]; conserved by the flow, multiplied by e^2 at
  // impact.
  std::optional<double> MechanicalEnergy(const double* y, const double* z,
                                         const double* p) const override;
};

// Closed form: time of the k-th impact (k = 0, 1, ...) of a ball released at t = 0 from height
// h0 >= 0 with upward velocity v0, for parameters p = {g, e}. With the impact speed
// u = sqrt(v0^2 + 2 g h0) and t0 = (v0 + u) / g, the k-th impact is at
//   t_k = t0 + (2 u / g) (e + e^2 + ... + e^k).
double BouncingBallImpactTime(int k, double h0, double v0, const double* p);
// The accumulation time of the impacts for e < 1 (Zeno time), t0 + (2 u / g) e / (1 - e);
// infinity for e = 1.
double BouncingBallZenoTime(double h0, double v0, const double* p);

// A new bouncing_ball model (registered in BuiltinModels() under that name).
std::unique_ptr<HybridModel> MakeBouncingBall();

}  // namespace hybridgait
