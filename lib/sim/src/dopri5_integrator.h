// Explicit Dormand-Prince 5(4) with its 4th-order continuous extension and rootfinding on the dense
// output (J. R. Dormand, P. J. Prince, "A family of embedded Runge-Kutta formulae", J. Comput. Appl.
// Math. 6:19-26, 1980; dense output and step-size control as described in E. Hairer, S. P. Norsett,
// G. Wanner, "Solving Ordinary Differential Equations I", 2nd ed., section II.6 and II.4).
//
// For models whose right-hand side costs well under a microsecond, CVODE's fixed cost per step
// dominates and this integrator is several times faster at the same tolerance
// (measured: see BENCHMARKS.md).
//
// Internal to the simulator layer: the integrator for kN states, instantiated for the sizes of the
// built-in models in two translation units. The small sizes (2, 4, 6) are compiled without
// auto-vectorisation (dopri5_small.cc): a model's right-hand side writes its derivatives one by
// one, and the next stage's sums, vectorised, read them back two at a time right after, a load
// that the processor cannot forward from two pending stores; that stall, in every stage, was a
// quarter of the simplest walker's time per stride (BENCHMARKS.md). The larger systems (16, 20,
// any size) gain from vectors and are compiled as usual (dopri5_integrator.cc).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include "hybridgait/core/errors.h"
#include "hybridgait/sim/integrator.h"

namespace hybridgait::dopri5_internal {

// Butcher tableau of DOPRI5.
inline constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
inline constexpr double a21 = 1.0 / 5;
inline constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
inline constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
inline constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                        a54 = -212.0 / 729;
inline constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                        a64 = 49.0 / 176, a65 = -5103.0 / 18656;
inline constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192,
                        a75 = -2187.0 / 6784, a76 = 11.0 / 84;
// Error estimate: 5th-order minus embedded 4th-order weights.
inline constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                        e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
// Continuous extension.
inline constexpr double d1 = -12715105075.0 / 11282082432, d3 = 87487479700.0 / 32700410799,
                        d4 = -10690763975.0 / 1880347072, d5 = 701980252875.0 / 199316789632,
                        d6 = -1453857185.0 / 822651844, d7 = 69997945.0 / 29380423;

// kN > 0: compiled for exactly kN states (the loops over the state unroll and the vectors are one
// fixed block, which is what a hand-written loop for one model gets); kN = 0: any number, problem.ny.
template <int kN>
class Dopri5Integrator final : public Integrator {
 public:
  Dopri5Integrator(const Problem& problem, const SimulatorOptions& options)
      : p_(problem),
        rtol_(options.rtol),
        atol_(options.atol),
        max_step_(options.max_step > 0 ? options.max_step : std::numeric_limits<double>::infinity()),
        max_steps_(options.max_steps),
        rhs_user_(problem.RhsUser()),
        check_finite_(problem.integrator_checks_finite) {
    Require(problem.ny > 0 && problem.rhs != nullptr, "Dopri5Integrator: empty problem");
    Require(problem.ng == 0 || (problem.roots != nullptr && problem.directions != nullptr),
            "Dopri5Integrator: root functions need a callback and directions");
    Require(kN == 0 || problem.ny == kN, "Dopri5Integrator: wrong number of states");
    const auto n = static_cast<size_t>(p_.ny), ng = static_cast<size_t>(p_.ng);
    if constexpr (kN == 0) store_.assign(kVectors * n, 0.0);
    double* v = store_.data();
    for (double** u : {&y_, &y1_, &k1_, &k2_, &k3_, &k4_, &k5_, &k6_, &k7_, &tmp_, &yi_}) {
      *u = v;
      v += n;
    }
    for (double** u : {&r1_, &r2_, &r3_, &r4_, &r5_}) {
      *u = v;
      v += n;
    }
    for (auto* g : {&g_old_, &g_new_, &g_mid_}) g->assign(ng, 0.0);
    roots_.assign(ng, 0);
    dirs_.assign(problem.directions, problem.directions + ng);
    error_[0] = '\0';
  }

  Dopri5Integrator(const Dopri5Integrator&) = delete;  // points into its own storage
  Dopri5Integrator& operator=(const Dopri5Integrator&) = delete;

  void Reset(double t0, const double* y0) override {
    t_ = t0;
    t_old_ = t0;
    std::memcpy(y_, y0, sizeof(double) * n());
    have_k1_ = false;
    saw_nonfinite_ = false;
    h_ = 0;
    err_old_ = 1e-4;
    have_step_ = false;
    dense_valid_ = false;
    dense_ready_ = false;
    root_pending_ = false;
    if (p_.ng > 0) {
      Roots(t_, y_, g_old_.data());
    }
  }

  void SetStopTime(double t_stop) override { t_stop_ = t_stop; }
  void SetStepLimit(long steps) override { max_steps_ = steps; }

  Outcome Advance(double tout, double* t, double* y) override {
    // A root found in the last step beyond an earlier request: the requests before it are
    // answered first (samples between tout and the root), then the root.
    if (root_pending_) {
      if (tout < t_root_) {
        Interpolate(tout, y);
        *t = tout;
        return Outcome::kReachedTout;
      }
      root_pending_ = false;
      Interpolate(t_root_, y);
      *t = t_root_;
      return Outcome::kRoot;
    }
    // A request inside the last step is answered by interpolation.
    if (have_step_ && tout <= t_ && tout >= t_old_) {
      Interpolate(tout, y);
      *t = tout;
      return Outcome::kReachedTout;
    }
    // A failure returns the last accepted point, where the integration stopped (as CVODE does).
    const auto failure = [&] {
      std::memcpy(y, y_, sizeof(double) * n());
      *t = t_;
      return Outcome::kFailure;
    };
    if (!have_k1_) {
      if (!Rhs(t_, y_, k1_)) return failure();
      have_k1_ = true;
      if (h_ == 0) h_ = InitialStep();
    }
    long steps_here = 0;
    const double t_end = std::min(tout, t_stop_);
    while (true) {
      if (t_ >= t_end) {  // only at the stop time
        std::memcpy(y, y_, sizeof(double) * n());
        *t = t_;
        return Outcome::kReachedTout;
      }
      if (++steps_here > max_steps_) {
        std::snprintf(error_, sizeof(error_), "more than %ld steps before t = %.9g", max_steps_,
                      t_end);
        return failure();
      }
      if (!Step(t_stop_)) return failure();
      // Roots in (t_old_, t_]: the earliest one, and every other one within the time tolerance.
      if (p_.ng > 0) {
        double t_root = 0;
        if (LocateRoots(&t_root)) {
          if (t_root > tout) {  // tout first; the root at the next call
            root_pending_ = true;
            t_root_ = t_root;
            Interpolate(tout, y);
            *t = tout;
            return Outcome::kReachedTout;
          }
          Interpolate(t_root, y);
          *t = t_root;
          return Outcome::kRoot;
        }
      }
      if (t_ >= tout) {
        Interpolate(tout, y);
        *t = tout;
        return Outcome::kReachedTout;
      }
    }
  }

  const int* roots_found() const override { return roots_.data(); }

  bool Interpolate(double t, double* y) const override {
    if (!have_step_ || !dense_valid_) {
      if (t != t_) return false;
      std::memcpy(y, y_, sizeof(double) * n());
      return true;
    }
    const double h = t_ - t_old_;
    const double fuzz = 100 * std::numeric_limits<double>::epsilon() * std::max(std::abs(t_), 1.0);
    if (t < t_old_ - fuzz || t > t_ + fuzz) return false;
    if (!dense_ready_) DenseCoefficients();
    const double s = (t - t_old_) / h, s1 = 1 - s;
    for (int i = 0; i < n(); ++i) {
      y[i] = r1_[i] + s * (r2_[i] + s1 * (r3_[i] + s * (r4_[i] + s1 * r5_[i])));
    }
    return true;
  }

  double last_step_start() const override { return t_old_; }

  void AddCounters(SimulationCounters* c) const override {
    c->steps += steps_;
    c->rhs_evals += rhs_evals_;
    c->root_evals += root_evals_;
  }

  const char* last_error() const override { return error_; }
  bool saw_nonfinite() const override { return saw_nonfinite_; }

 private:
  static constexpr int kVectors = 16;  // y_ .. yi_ and r1_ .. r5_
  int n() const { return kN > 0 ? kN : p_.ny; }

  bool Rhs(double t, const double* y, double* f) {
    ++rhs_evals_;
    const int flag = p_.rhs(t, y, f, rhs_user_);
    if (flag < 0) std::snprintf(error_, sizeof(error_), "the right-hand side failed at t = %.9g", t);
    last_rhs_flag_ = flag;
    return flag >= 0;
  }
  void Roots(double t, const double* y, double* g) {
    ++root_evals_;
    p_.roots(t, y, g, p_.user);
  }

  double Norm(const double* e, const double* ya, const double* yb) const {
    double sum = 0;
    for (int i = 0; i < n(); ++i) {
      const double scale = atol_ + rtol_ * std::max(std::abs(ya[i]), std::abs(yb[i]));
      sum += (e[i] / scale) * (e[i] / scale);
    }
    return std::sqrt(sum / static_cast<double>(n()));
  }

  // Hairer's starting step: an explicit Euler step of size h0 estimates the second derivative.
  double InitialStep() {
    const double d0 = Norm(y_, y_, y_), d1n = Norm(k1_, y_, y_);
    double h0 = (d0 < 1e-5 || d1n < 1e-5) ? 1e-6 : 0.01 * d0 / d1n;
    h0 = std::min(h0, max_step_);
    for (int i = 0; i < n(); ++i) tmp_[i] = y_[i] + h0 * k1_[i];
    if (!Rhs(t_ + h0, tmp_, k2_)) return h0;
    for (int i = 0; i < n(); ++i) yi_[i] = (k2_[i] - k1_[i]) / h0;
    const double d2 = Norm(yi_, y_, y_);
    const double m = std::max(d1n, d2);
    const double h1 = m <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / m, 0.2);
    // Floor: a state near zero with a large rate makes Hairer's d0/d1 estimate vanish (a restart
    // right at an event); the error test shrinks a floor that is too large.
    const double floor = 1e-8 * std::max(std::abs(t_), 1.0);
    return std::min(std::max(std::min(100 * h0, h1), floor), max_step_);
  }

  // Dense-output coefficients of the last accepted step, from its start y1_, end y_, the
  // derivatives at both ends (k7_, k1_ after the FSAL swap) and its stages k3_..k6_.
  void DenseCoefficients() const {
    const double h = t_ - t_old_;
    for (int i = 0; i < n(); ++i) {
      const double dy = y_[i] - y1_[i];
      const double bspl = h * k7_[i] - dy;
      r1_[i] = y1_[i];
      r2_[i] = dy;
      r3_[i] = bspl;
      r4_[i] = dy - h * k1_[i] - bspl;
      r5_[i] = h * (d1 * k7_[i] + d3 * k3_[i] + d4 * k4_[i] + d5 * k5_[i] + d6 * k6_[i] +
                    d7 * k1_[i]);
    }
    dense_ready_ = true;
  }

  // Whether the stages of the step just computed are all finite: x - x is 0 for a finite x and NaN
  // otherwise, so one sum tests them all (for a right-hand side that does not test its values).
  bool StagesFinite() const {
    double sum = 0;
    for (const double* k : {k1_, k2_, k3_, k4_, k5_, k6_, k7_}) {
      for (int i = 0; i < n(); ++i) sum += k[i] - k[i];
    }
    return sum == 0;
  }

  // One accepted step from (t_, y_) with k1_ = f(t_, y_); retries with smaller steps on rejection.
  bool Step(double t_stop) {
    const int n = this->n();
    int failures = 0;
    // The stages below overwrite what the last step's dense output is formed from.
    if (have_step_ && !dense_ready_) dense_valid_ = false;
    while (true) {
      double h = std::min(h_, max_step_);
      bool last = false;
      if (t_ + h >= t_stop) {
        h = t_stop - t_;
        last = true;
      }
      if (h <= 16 * std::numeric_limits<double>::epsilon() * std::max(std::abs(t_), 1.0)) {
        std::snprintf(error_, sizeof(error_), "step size underflow at t = %.9g", t_);
        return false;
      }
      const double* y = y_;
      for (int i = 0; i < n; ++i) tmp_[i] = y[i] + h * a21 * k1_[i];
      bool ok = Rhs(t_ + c2 * h, tmp_, k2_);
      for (int i = 0; ok && i < n; ++i) tmp_[i] = y[i] + h * (a31 * k1_[i] + a32 * k2_[i]);
      ok = ok && Rhs(t_ + c3 * h, tmp_, k3_);
      for (int i = 0; ok && i < n; ++i) {
        tmp_[i] = y[i] + h * (a41 * k1_[i] + a42 * k2_[i] + a43 * k3_[i]);
      }
      ok = ok && Rhs(t_ + c4 * h, tmp_, k4_);
      for (int i = 0; ok && i < n; ++i) {
        tmp_[i] = y[i] + h * (a51 * k1_[i] + a52 * k2_[i] + a53 * k3_[i] + a54 * k4_[i]);
      }
      ok = ok && Rhs(t_ + c5 * h, tmp_, k5_);
      for (int i = 0; ok && i < n; ++i) {
        tmp_[i] = y[i] + h * (a61 * k1_[i] + a62 * k2_[i] + a63 * k3_[i] + a64 * k4_[i] +
                              a65 * k5_[i]);
      }
      ok = ok && Rhs(t_ + h, tmp_, k6_);
      for (int i = 0; ok && i < n; ++i) {
        y1_[i] = y[i] + h * (a71 * k1_[i] + a73 * k3_[i] + a74 * k4_[i] + a75 * k5_[i] +
                             a76 * k6_[i]);
      }
      ok = ok && Rhs(t_ + h, y1_, k7_);
      if (!ok) {
        if (last_rhs_flag_ < 0 || ++failures > 20) {
          if (error_[0] == '\0' || last_rhs_flag_ > 0) {
            std::snprintf(error_, sizeof(error_),
                          "the right-hand side kept failing near t = %.9g", t_);
          }
          return false;
        }
        h_ = 0.25 * h;
        continue;
      }
      if (check_finite_ && !StagesFinite()) {
        saw_nonfinite_ = true;
        if (++failures > 20) {
          std::snprintf(error_, sizeof(error_),
                        "the right-hand side was not finite near t = %.9g, even with steps "
                        "4^20 times shorter",
                        t_);
          return false;
        }
        h_ = 0.25 * h;
        continue;
      }
      for (int i = 0; i < n; ++i) {
        yi_[i] = h * (e1 * k1_[i] + e3 * k3_[i] + e4 * k4_[i] + e5 * k5_[i] + e6 * k6_[i] +
                      e7 * k7_[i]);
      }
      const double err = std::max(Norm(yi_, y_, y1_), 1e-10);
      if (err <= 1.0) {
        // Accepted. The dense-output coefficients for [t_, t_ + h] are formed when first asked
        // for (DenseCoefficients): most steps contain no root and no output time.
        t_old_ = t_;
        t_ = last ? t_stop : t_ + h;
        std::swap(y_, y1_);   // y1_: the step's start
        std::swap(k1_, k7_);  // FSAL; k7_: the derivative at the step's start
        have_step_ = true;
        dense_valid_ = true;
        dense_ready_ = false;
        ++steps_;
        // PI step-size control (Hairer, Norsett, Wanner, section IV.2), beta = 0.04.
        const double factor =
            std::clamp(0.9 * std::pow(err, -0.2 + 0.75 * 0.04) * std::pow(err_old_, -0.04),
                       0.2, 10.0);
        err_old_ = std::max(err, 1e-4);
        h_ = h * (failures > 0 ? std::min(factor, 1.0) : factor);
        return true;
      }
      ++failures;
      h_ = h * std::max(0.2, 0.9 * std::pow(err, -0.2));
    }
  }

  // Sign changes of the root functions over the last step, in their allowed directions; locates the
  // earliest by the Illinois method on the dense output and reports every function that changes
  // sign by then. Returns the root time (on the far side of the crossing, as CVODE does).
  bool LocateRoots(double* t_root) {
    Roots(t_, y_, g_new_.data());
    const auto changes = [this](const std::vector<double>& ga, const std::vector<double>& gb,
                                size_t i) {
      // From a nonzero value to zero or to the other sign, in an allowed direction.
      if (ga[i] == 0) return false;
      if (gb[i] != 0 && (ga[i] < 0) == (gb[i] < 0)) return false;
      const int dir = ga[i] < 0 ? 1 : -1;
      return dirs_[i] == 0 || dirs_[i] == dir;
    };
    bool any = false;
    for (size_t i = 0; i < g_new_.size(); ++i) any = any || changes(g_old_, g_new_, i);
    if (!any) {
      // Carry the signs to the next step. A function that is exactly zero here keeps its previous
      // sign (one that started at zero takes its sign from the first nonzero value), so a crossing
      // that lands exactly on a step boundary is still seen.
      for (size_t i = 0; i < g_new_.size(); ++i) {
        if (g_new_[i] != 0) g_old_[i] = g_new_[i];
      }
      return false;
    }
    // Illinois iteration on [lo, hi], bracketing the earliest crossing.
    double lo = t_old_, hi = t_;
    std::vector<double>& g_lo = g_old_;
    std::vector<double>& g_hi = g_new_;
    const double tol = 100 * std::numeric_limits<double>::epsilon() *
                       std::max({std::abs(t_), std::abs(t_ - t_old_), 1.0});
    int side = 0;
    double alpha = 1.0;
    for (int iter = 0; iter < 200 && hi - lo > tol; ++iter) {
      // Secant point of the function with the largest relative move, weighted for Illinois.
      double best = -1, t_mid = 0.5 * (lo + hi);
      for (size_t i = 0; i < g_hi.size(); ++i) {
        if (!changes(g_lo, g_hi, i)) continue;
        const double frac = g_hi[i] / (g_hi[i] - alpha * g_lo[i]);
        if (frac > best) {
          best = frac;
          t_mid = hi - frac * (hi - lo);
        }
      }
      t_mid = std::clamp(t_mid, lo + 0.1 * tol, hi - 0.1 * tol);
      Interpolate(t_mid, yi_);
      Roots(t_mid, yi_, g_mid_.data());
      bool crossed = false;
      for (size_t i = 0; i < g_mid_.size(); ++i) crossed = crossed || changes(g_lo, g_mid_, i);
      if (crossed) {
        hi = t_mid;
        std::swap(g_hi, g_mid_);
        alpha = side == 1 ? alpha * 0.5 : 1.0;
        side = 1;
      } else {
        lo = t_mid;
        std::swap(g_lo, g_mid_);
        alpha = side == -1 ? alpha * 2.0 : 1.0;
        side = -1;
      }
    }
    for (size_t i = 0; i < roots_.size(); ++i) {
      roots_[i] = changes(g_lo, g_hi, i) ? (g_lo[i] < 0 ? 1 : -1) : 0;
    }
    *t_root = hi;
    return true;
  }

  Problem p_;
  double rtol_, atol_, max_step_;
  long max_steps_;
  double t_ = 0, t_old_ = 0, h_ = 0, err_old_ = 1e-4;
  double t_stop_ = std::numeric_limits<double>::infinity();
  bool have_k1_ = false, have_step_ = false;
  bool dense_valid_ = false;          // the last step's dense output can still be formed
  bool root_pending_ = false;         // the last step's root t_root_ lies beyond the last request
  double t_root_ = 0;
  mutable bool dense_ready_ = false;  // r1_..r5_ hold it
  int last_rhs_flag_ = 0;
  void* rhs_user_;
  bool check_finite_;
  bool saw_nonfinite_ = false;  // since the last Reset
  // The state-sized vectors, in one block: y_ .. yi_, then the dense output r1_ .. r5_ (written
  // by the const Interpolate). Swapped by their pointers.
  std::conditional_t<(kN > 0), std::array<double, kVectors * static_cast<size_t>(kN)>,
                     std::vector<double>>
      store_{};
  double *y_ = nullptr, *y1_ = nullptr, *k1_ = nullptr, *k2_ = nullptr, *k3_ = nullptr,
         *k4_ = nullptr, *k5_ = nullptr, *k6_ = nullptr, *k7_ = nullptr, *tmp_ = nullptr,
         *yi_ = nullptr;
  double *r1_ = nullptr, *r2_ = nullptr, *r3_ = nullptr, *r4_ = nullptr, *r5_ = nullptr;
  std::vector<double> g_old_, g_new_, g_mid_;
  std::vector<int> roots_, dirs_;
  long steps_ = 0, rhs_evals_ = 0, root_evals_ = 0;
  char error_[256];
};

// Integrators for 2, 4 and 6 states (dopri5_small.cc); nullptr for any other size.
std::unique_ptr<Integrator> MakeSmallDopri5Integrator(const Integrator::Problem& problem,
                                                      const SimulatorOptions& options);

}  // namespace hybridgait::dopri5_internal
