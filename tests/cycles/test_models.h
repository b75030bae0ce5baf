// Small hybrid models with closed-form limit cycles and multipliers, for the cycles tests.
#pragma once

#include <cmath>

#include "hybridgait/core/model_impl.h"

namespace hybridgait::cycles_test {

inline Layout WheelParameters(double slope, double alpha) {
  return Layout("parameter", {{"slope", "rad", slope, "ground slope, downhill"},
                              {"alpha", "rad", alpha, "half the angle between spokes"},
                              {"g", "m/s^2", 9.8, "gravity"},
                              {"l", "m", 1.0, "spoke length"}});
}

// The rimless wheel (models/rimless_wheel/README.md; Coleman 1998, Tedrake ch. 4): theta'' =
// (g/l) sin theta, touchdown when theta rises through slope + alpha, theta+ = slope - alpha,
// dtheta+ = cos(2 alpha) dtheta-. Fixed point omega* = cot(2 alpha) sqrt(4 (g/l) sin(alpha)
// sin(slope)), multiplier cos^2(2 alpha).
// pin_theta = true: theta is a dependent coordinate of the section (the usual choice).
// pin_theta = false: both states are free and periodic and nothing is dependent, so the section
// coordinates contain the flow direction.
class RimlessWheel final : public ModelImpl<RimlessWheel, 2, 1> {
 public:
  explicit RimlessWheel(bool pin_theta = true, double slope = 0.08, double alpha = M_PI / 8)
      : ModelImpl("test_rimless_wheel", "rimless wheel",
                  Layout("continuous state", {{"theta", "rad", slope - alpha, "stance spoke angle"},
                                              {"dtheta", "rad/s", 1.0, "its rate"}}),
                  Layout("discrete state", {}), WheelParameters(slope, alpha),
                  {{"touchdown", Direction::kRising, 0, "next spoke hits the ground"}},
                  pin_theta ? SectionSpec{{"dtheta"}, {"dtheta"}, {"theta"}, "after touchdown"}
                            : SectionSpec{{"theta", "dtheta"}, {"theta", "dtheta"}, {}, ""}),
        pin_theta_(pin_theta) {}
  template <typename T>
  void Flow(double, const T* y, const double*, const double* p, T* dydt) const {
    using std::sin;
    dydt[0] = y[1];
    dydt[1] = (p[2] / p[3]) * sin(y[0]);
  }
  template <typename T>
  void Guards(double, const T* y, const double*, const double* p, T* g) const {
    g[0] = y[0] - (p[0] + p[1]);
  }
  bool Active(int, double, const double*, const double*, const double*) const { return true; }
  template <typename T>
  bool Jump(int, double, const T* y, const double*, const double* p, T* y_plus, double*) const {
    y_plus[0] = T(p[0] - p[1]);
    y_plus[1] = std::cos(2 * p[1]) * y[1];
    return true;
  }
  template <typename T>
  void Complete(const T* y_in, const double*, const double* p, T* y_out) const {
    y_out[0] = pin_theta_ ? T(p[0] - p[1]) : y_in[0];
    y_out[1] = y_in[1];
  }

  static double FixedPoint(double slope, double alpha, double g = 9.8, double l = 1.0) {
    return std::sqrt(4 * (g / l) * std::sin(alpha) * std::sin(slope)) / std::tan(2 * alpha);
  }
  static double Multiplier(double alpha) { return std::pow(std::cos(2 * alpha), 2); }

 private:
  bool pin_theta_;
};

// A rimless wheel whose spokes alternate in spacing: 2a, 2b, 2a, ... Two touchdowns per period,
// tracked by the discrete state `phase` (0: the next spacing is 2a, 1: it is 2b). The stride ends
// at touchdown `end_event` (0: "touchdown_a", 1: "touchdown_b"), so the Poincare section can be
// taken after either event. Closed form (energy along each segment, cos(2a) / cos(2b) at each
// impact): the multiplier is cos^2(2a) cos^2(2b) whichever the section.
class AlternatingWheel final : public ModelImpl<AlternatingWheel, 2, 2> {
 public:
  explicit AlternatingWheel(int end_event, double slope = 0.1, double a = 0.35, double b = 0.4)
      : ModelImpl("test_alternating_wheel", "rimless wheel with alternating spokes",
                  Layout("continuous state", {{"theta", "rad", slope - a, "stance spoke angle"},
                                              {"dtheta", "rad/s", 1.0, "its rate"}}),
                  Layout("discrete state", {{"phase", "1", end_event == 0 ? 1.0 : 0.0,
                                             "0: next spacing 2a, 1: next spacing 2b"}}),
                  Layout("parameter", {{"slope", "rad", slope, ""},
                                       {"a", "rad", a, ""},
                                       {"b", "rad", b, ""},
                                       {"g", "m/s^2", 9.8, ""},
                                       {"l", "m", 1.0, ""}}),
                  {{"touchdown_a", Direction::kRising, 0, "spoke after spacing 2a lands"},
                   {"touchdown_b", Direction::kRising, 0, "spoke after spacing 2b lands"}},
                  SectionSpec{{"dtheta"}, {"dtheta"}, {"theta"}, ""}),
        end_event_(end_event) {}
  template <typename T>
  void Flow(double, const T* y, const double*, const double* p, T* dydt) const {
    using std::sin;
    dydt[0] = y[1];
    dydt[1] = (p[3] / p[4]) * sin(y[0]);
  }
  template <typename T>
  void Guards(double, const T* y, const double*, const double* p, T* g) const {
    g[0] = y[0] - (p[0] + p[1]);
    g[1] = y[0] - (p[0] + p[2]);
  }
  bool Active(int event, double, const double*, const double* z, const double*) const {
    return static_cast<int>(z[0]) == event;
  }
  template <typename T>
  bool Jump(int event, double, const T* y, const double*, const double* p, T* y_plus,
            double* z_plus) const {
    const double half = event == 0 ? p[1] : p[2];
    y_plus[0] = T(p[0] - half);
    y_plus[1] = std::cos(2 * half) * y[1];
    z_plus[0] = event == 0 ? 1.0 : 0.0;
    return event == end_event_;
  }
  template <typename T>
  void Complete(const T* y_in, const double* z, const double* p, T* y_out) const {
    // Phase 1 starts after a touchdown_a (theta = slope - a), phase 0 after a touchdown_b.
    y_out[0] = T(p[0] - (static_cast<int>(z[0]) == 1 ? p[1] : p[2]));
    y_out[1] = y_in[1];
  }

  // dtheta on the section after touchdown `end_event` at the fixed point.
  static double FixedPoint(int end_event, double s, double a, double b, double g = 9.8,
                           double l = 1.0) {
    if (end_event == 1) std::swap(a, b);
    // Section after the touchdown that follows spacing a: roll from s - a to s + b, impact cos 2b,
    // roll from s - b to s + a, impact cos 2a.
    const double k1 = 2 * (g / l) * (std::cos(s - a) - std::cos(s + b));
    const double k2 = 2 * (g / l) * (std::cos(s - b) - std::cos(s + a));
    const double ca2 = std::pow(std::cos(2 * a), 2), cb2 = std::pow(std::cos(2 * b), 2);
    return std::sqrt(ca2 * (cb2 * k1 + k2) / (1 - ca2 * cb2));
  }
  static double Multiplier(double a, double b) {
    return std::pow(std::cos(2 * a) * std::cos(2 * b), 2);
  }

 private:
  int end_event_;
};

// A limit-cycle oscillator (Hopf normal form): x' = mu x (1 - r^2) - omega y,
// y' = mu y (1 - r^2) + omega x. The unit circle is the cycle, period 2 pi / omega, multiplier
// exp(-4 pi mu / omega). The stride ends when y rises through 0 with x > 0 (identity jump); y is
// the section's dependent coordinate (0).
class Hopf final : public ModelImpl<Hopf, 2, 1> {
 public:
  Hopf()
      : ModelImpl("test_hopf", "Hopf normal form",
                  Layout("continuous state", {{"x", "1", 1.2, ""}, {"y", "1", 0.0, ""}}),
                  Layout("discrete state", {}),
                  Layout("parameter", {{"mu", "1", 0.1, "attraction"},
                                       {"omega", "rad/s", 1.0, "angular speed"}}),
                  {{"cross", Direction::kRising, 0, "y rises through 0 with x > 0"}},
                  SectionSpec{{"x"}, {"x"}, {"y"}, ""}) {}
  template <typename T>
  void Flow(double, const T* y, const double*, const double* p, T* dydt) const {
    const T s = p[0] * (1.0 - y[0] * y[0] - y[1] * y[1]);
    dydt[0] = s * y[0] - p[1] * y[1];
    dydt[1] = s * y[1] + p[1] * y[0];
  }
  template <typename T>
  void Guards(double, const T* y, const double*, const double*, T* g) const {
    g[0] = y[1];
  }
  bool Active(int, double, const double* y, const double*, const double*) const {
    return y[0] > 0;
  }
  template <typename T>
  bool Jump(int, double, const T* y, const double*, const double*, T* y_plus, double*) const {
    y_plus[0] = y[0];
    y_plus[1] = y[1];
    return true;
  }
  template <typename T>
  void Complete(const T* y_in, const double*, const double*, T* y_out) const {
    y_out[0] = y_in[0];
    y_out[1] = T(0.0);
  }
};

}  // namespace hybridgait::cycles_test
