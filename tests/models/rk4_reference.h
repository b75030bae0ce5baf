// A deliberately simple, independent integrator for model tests that must not depend on the
// simulator under test: classical fixed-step Runge-Kutta 4 on a HybridModel's flow map, with the
// first active crossing of one event located by bisection on the length of the last step. Global
// error ~ (step)^4: 1e-3 gives ~1e-12 over a stride of a few time units. Test use only.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/model.h"

namespace hybridgait::testing {

struct Rk4Crossing {
  bool found = false;
  double time = 0;         // of the crossing, from the start
  Eigen::VectorXd y_minus;  // state at the crossing
  double max_energy_drift = 0;  // max |E(t) - E(0)| over the steps, when the model defines E
};

// Integrates from (t = 0, y0) until event `event` crosses zero in its declared direction while it
// is active at both ends of the step, or until t_max.
inline Rk4Crossing Rk4ToEvent(const HybridModel& model, const Eigen::VectorXd& y0, const double* z,
                              const double* p, int event, double step, double t_max) {
  const int n = model.ny();
  Eigen::VectorXd k1(n), k2(n), k3(n), k4(n), tmp(n), g(model.ne());
  auto rk4 = [&](double t, const Eigen::VectorXd& y, double h) {
    model.FlowMap(t, y.data(), z, p, k1.data());
    tmp = y + 0.5 * h * k1;
    model.FlowMap(t + 0.5 * h, tmp.data(), z, p, k2.data());
    tmp = y + 0.5 * h * k2;
    model.FlowMap(t + 0.5 * h, tmp.data(), z, p, k3.data());
    tmp = y + h * k3;
    model.FlowMap(t + h, tmp.data(), z, p, k4.data());
    return Eigen::VectorXd(y + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
  };
  auto guard = [&](const Eigen::VectorXd& y) {
    model.EventFunctions(0.0, y.data(), z, p, g.data());
    return g[event];
  };
  const Direction dir = model.events()[static_cast<size_t>(event)].direction;
  auto crossed = [&](double before, double after) {
    switch (dir) {
      case Direction::kRising:
        return before < 0 && after >= 0;
      case Direction::kFalling:
        return before > 0 && after <= 0;
      case Direction::kEither:
        return (before < 0 && after >= 0) || (before > 0 && after <= 0);
    }
    return false;
  };
  const auto e0 = model.MechanicalEnergy(y0.data(), z, p);
  Rk4Crossing out;
  Eigen::VectorXd y = y0;
  double t = 0;
  while (t < t_max) {
    const Eigen::VectorXd next = rk4(t, y, step);
    const bool active = model.EventActive(event, t, y.data(), z, p) &&
                        model.EventActive(event, t + step, next.data(), z, p);
    if (e0) {
      out.max_energy_drift =
          std::max(out.max_energy_drift, std::abs(*model.MechanicalEnergy(next.data(), z, p) - *e0));
    }
    if (active && crossed(guard(y), guard(next))) {
      // Bisect on the length s of one RK4 step from (t, y): each trial is itself an RK4 step, so
      // the located state has the integrator's accuracy.
      double lo = 0, hi = step;
      const double g_lo = guard(y);
      for (int it = 0; it < 200 && hi - lo > 1e-15 * (1.0 + t); ++it) {
        const double mid = 0.5 * (lo + hi);
        const double g_mid = guard(rk4(t, y, mid));
        if ((g_mid < 0) == (g_lo < 0) && g_mid != 0) {
          lo = mid;
        } else {
          hi = mid;
        }
      }
      out.found = true;
      out.time = t + hi;
      out.y_minus = rk4(t, y, hi);
      return out;
    }
    y = next;
    t += step;
  }
  return out;
}

}  // namespace hybridgait::testing
