// Small hybrid systems with closed-form event times, for the simulator's tests and benchmarks.
#pragma once

#include <cmath>

#include "hybridgait/core/model_impl.h"

namespace hybridgait::testing {

// A ball bouncing on the ground: h'' = -g; impact when h falls through 0; v+ = -e v-. Every
// impact ends a "stride". Closed form from h(0) = h0, v(0) = 0: first impact at sqrt(2 h0 / g),
// then flights of 2 e^k v1 / g with v1 = sqrt(2 g h0).
class Ball final : public ModelImpl<Ball, 2, 1> {
 public:
  Ball()
      : ModelImpl("ball", "bouncing ball",
                  Layout("continuous state",
                         {{"h", "m", 1.0, "height"}, {"v", "m/s", 0.0, "velocity"}}),
                  Layout("discrete state", {}),
                  Layout("parameter", {{"g", "m/s^2", 9.81, "gravity"},
                                       {"e", "1", 0.8, "restitution"}}),
                  {{"impact", Direction::kFalling, 0, "h falls through 0"}},
                  {{"v"}, {"v"}, {"h"}, "just after impact"}) {}
  template <typename T>
  void Flow(double, const T* y, const double*, const double* p, T* dydt) const {
    dydt[0] = y[1];
    dydt[1] = T(-p[0]);
  }
  template <typename T>
  void Guards(double, const T* y, const double*, const double*, T* g) const {
    g[0] = y[0];
  }
  bool Active(int, double, const double*, const double*, const double*) const { return true; }
  template <typename T>
  bool Jump(int, double, const T* y, const double*, const double* p, T* y_plus, double*) const {
    y_plus[0] = y[0];
    y_plus[1] = -p[1] * y[1];
    return true;
  }
};

// Two independent clocks x1' = x2' = -1 with events "x1 falls through 0" (priority p1) and
// "x2 falls through 0" (priority p2); each jump resets its clock to its period; only event 0 ends a
// stride. Starting both at the same value makes the events simultaneous.
class Clocks final : public ModelImpl<Clocks, 2, 2> {
 public:
  explicit Clocks(int priority0 = 0, int priority1 = 0)
      : ModelImpl("clocks", "two clocks",
                  Layout("continuous state", {{"x1", "s", 1.0, ""}, {"x2", "s", 1.0, ""}}),
                  Layout("discrete state", {{"count1", "1", 0.0, ""}, {"count2", "1", 0.0, ""}}),
                  Layout("parameter", {{"period1", "s", 1.0, ""}, {"period2", "s", 1.0, ""}}),
                  {{"tick1", Direction::kFalling, priority0, ""},
                   {"tick2", Direction::kFalling, priority1, ""}},
                  {}) {}
  template <typename T>
  void Flow(double, const T*, const double*, const double*, T* dydt) const {
    dydt[0] = T(-1.0);
    dydt[1] = T(-1.0);
  }
  template <typename T>
  void Guards(double, const T* y, const double*, const double*, T* g) const {
    g[0] = y[0];
    g[1] = y[1];
  }
  bool Active(int, double, const double*, const double*, const double*) const { return true; }
  template <typename T>
  bool Jump(int event, double, const T* y, const double* z, const double* p, T* y_plus,
            double* z_plus) const {
    y_plus[0] = y[0];
    y_plus[1] = y[1];
    z_plus[0] = z[0];
    z_plus[1] = z[1];
    y_plus[event] = T(p[event]);
    // Record the order of application: count of the other clock at the time of this jump.
    z_plus[event] = z[event] + 1.0 + 10.0 * z[1 - event];
    return event == 0;
  }
};

// Harmonic oscillator x'' = -x with the event "x rises through `level`", always active. With
// level = 0 the jump (identity, plus an optional nudge of x) leaves the state on the guard, which
// must not be taken for a new event. Stride time 2 pi.
class Oscillator final : public ModelImpl<Oscillator, 2, 1> {
 public:
  Oscillator()
      : ModelImpl("oscillator", "x'' = -x",
                  Layout("continuous state", {{"x", "1", 0.0, ""}, {"v", "1", 1.0, ""}}),
                  Layout("discrete state", {}),
                  Layout("parameter", {{"level", "1", 0.0, ""}, {"nudge", "1", 0.0, ""}}),
                  {{"up", Direction::kRising, 0, "x rises through level"}}, {}) {}
  template <typename T>
  void Flow(double, const T* y, const double*, const double*, T* dydt) const {
    dydt[0] = y[1];
    dydt[1] = -y[0];
  }
  template <typename T>
  void Guards(double, const T* y, const double*, const double* p, T* g) const {
    g[0] = y[0] - p[0];
  }
  bool Active(int, double, const double*, const double*, const double*) const { return true; }
  template <typename T>
  bool Jump(int, double, const T* y, const double*, const double* p, T* y_plus, double*) const {
    y_plus[0] = y[0] + p[1];
    y_plus[1] = y[1];
    return true;
  }
};

// x' = 1 from x = -1 with the event "x - offset rises through 0", active only while x > 0.
// offset = 0.5: a genuine event at t = 1.5. offset = -0.5: the function is already positive when
// the event becomes active at x = 0, which must be reported as armed past, not as an event.
class Ramp final : public ModelImpl<Ramp, 1, 1> {
 public:
  Ramp()
      : ModelImpl("ramp", "x' = 1",
                  Layout("continuous state", {{"x", "1", -1.0, ""}}), Layout("discrete state", {}),
                  Layout("parameter", {{"offset", "1", 0.5, ""}}),
                  {{"cross", Direction::kRising, 0, ""}}, {}) {}
  template <typename T>
  void Flow(double, const T*, const double*, const double*, T* dydt) const {
    dydt[0] = T(1.0);
  }
  template <typename T>
  void Guards(double, const T* y, const double*, const double* p, T* g) const {
    g[0] = y[0] - p[0];
  }
  bool Active(int, double, const double* y, const double*, const double*) const {
    return y[0] > 0;
  }
  template <typename T>
  bool Jump(int, double, const T* y, const double*, const double*, T* y_plus, double*) const {
    y_plus[0] = y[0] - 3.0;
    return true;
  }
};

}  // namespace hybridgait::testing
