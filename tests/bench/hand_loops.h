// Hand-written integration loops for the per-stride comparison of stride_bench.cc: what a careful
// programmer writes for one model without a library.
// - HandDopri5: Dormand-Prince 5(4) with the step control of lib/sim (Hairer's starting step, PI
//   control with beta = 0.04, the same error norm and limits), guards evaluated at every step end
//   and the earliest sign change in an allowed direction located by the Illinois method on the
//   4th-order dense output (to 100 ulp of t), the dense-output coefficients formed only for steps
//   that contain a sign change. Fixed-size arrays, no allocation.
// - HandCvode: a bare CVODE Adams loop (fixed-point iteration, CVODE's rootfinding with the
//   guards' directions, CVodeReInit after every jump).
// A problem P provides kN, kNg, kDirections, Rhs(t, y, f), Guards(t, y, g) (activity folded in:
// an inactive guard returns a constant on its pre-crossing side) and Jump(roots, t, y) (applies
// the jump maps of the guards with roots[i] != 0 in index order, returns true if the stride ends).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

namespace hybridgait::bench {

struct LoopCounters {
  long steps = 0, rhs = 0, guards = 0, events = 0;
};

template <class P, class = void>
struct HasSmooth : std::false_type {};
template <class P>
struct HasSmooth<P, std::void_t<decltype(P::Smooth(static_cast<const int*>(nullptr)))>>
    : std::true_type {};
template <class P>
bool IsSmooth(const int* roots) {
  if constexpr (HasSmooth<P>::value) {
    return P::Smooth(roots);
  } else {
    return false;
  }
}

template <class P>
class HandDopri5 {
 public:
  static constexpr int N = P::kN, NG = P::kNg;
  HandDopri5(P* problem, double rtol, double atol) : p_(*problem), rtol_(rtol), atol_(atol) {}

  // One stride from (0, y0): integrates, applies jumps, restarts, until a jump ends the stride.
  // Returns false on failure. y_out: the state after the stride-ending jump; *t_out its time.
  // Not inlined, so that a profiler counts the stride as one call (BENCHMARKS.md, QF).
  __attribute__((noinline)) bool Stride(const double* y0, double t_max, double* y_out,
                                        double* t_out, LoopCounters* c) {
    double t = 0;
    std::memcpy(y_, y0, sizeof(y_));
    Restart(t);
    for (long n = 0; n < 1000000; ++n) {
      if (!Step(t_max)) return false;
      double t_root;
      if (LocateRoot(&t_root)) {
        Interpolate(t_root, y_);
        t_ = t_root;
        ++c->events;
        const bool smooth = IsSmooth<P>(roots_);
        const bool ends = p_.Jump(roots_, t_root, y_);
        if (!ends && smooth) {
          Continue(t_root);
          continue;
        }
        if (ends) {
          std::memcpy(y_out, y_, sizeof(y_));
          *t_out = t_root;
          c->steps += steps_;
          c->rhs += rhs_;
          c->guards += guards_;
          steps_ = rhs_ = guards_ = 0;
          return true;
        }
        Restart(t_root);
      }
      if (t_ >= t_max) return false;
    }
    return false;
  }

 private:
  static constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  static constexpr double a21 = 1.0 / 5, a31 = 3.0 / 40, a32 = 9.0 / 40, a41 = 44.0 / 45,
                          a42 = -56.0 / 15, a43 = 32.0 / 9, a51 = 19372.0 / 6561,
                          a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729,
                          a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                          a64 = 49.0 / 176, a65 = -5103.0 / 18656, a71 = 35.0 / 384,
                          a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784,
                          a76 = 11.0 / 84;
  static constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                          e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
  static constexpr double d1 = -12715105075.0 / 11282082432, d3 = 87487479700.0 / 32700410799,
                          d4 = -10690763975.0 / 1880347072, d5 = 701980252875.0 / 199316789632,
                          d6 = -1453857185.0 / 822651844, d7 = 69997945.0 / 29380423;

  void Rhs(double t, const double* y, double* f) {
    ++rhs_;
    p_.Rhs(t, y, f);
  }
  void Guards(double t, const double* y, double* g) {
    ++guards_;
    p_.Guards(t, y, g);
  }
  double Norm(const double* e, const double* ya, const double* yb) const {
    double sum = 0;
    for (int i = 0; i < N; ++i) {
      const double scale = atol_ + rtol_ * std::max(std::abs(ya[i]), std::abs(yb[i]));
      sum += (e[i] / scale) * (e[i] / scale);
    }
    return std::sqrt(sum / N);
  }
  void Restart(double t) {
    t_ = t;
    t_old_ = t;
    err_old_ = 1e-4;
    Guards(t_, y_, g_old_);
    Rhs(t_, y_, k1_);
    // Hairer's starting step.
    const double d0 = Norm(y_, y_, y_), d1n = Norm(k1_, y_, y_);
    const double h0 = (d0 < 1e-5 || d1n < 1e-5) ? 1e-6 : 0.01 * d0 / d1n;
    for (int i = 0; i < N; ++i) tmp_[i] = y_[i] + h0 * k1_[i];
    Rhs(t_ + h0, tmp_, k2_);
    for (int i = 0; i < N; ++i) yi_[i] = (k2_[i] - k1_[i]) / h0;
    const double m = std::max(d1n, Norm(yi_, y_, y_));
    const double h1 = m <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / m, 0.2);
    h_ = std::max(std::min(100 * h0, h1), 1e-8 * std::max(std::abs(t_), 1.0));
    dense_ready_ = false;
  }
  // Goes on from an event with no jump: the step in progress ends there, the next starts with
  // the step size the controller chose.
  void Continue(double t) {
    t_ = t;
    t_old_ = t;
    Rhs(t_, y_, k1_);
    Guards(t_, y_, g_old_);
    dense_ready_ = false;
  }
  bool Step(double t_stop) {
    int failures = 0;
    while (true) {
      double h = h_;
      if (t_ + h >= t_stop) h = t_stop - t_;
      if (h <= 16 * std::numeric_limits<double>::epsilon() * std::max(std::abs(t_), 1.0)) {
        return false;
      }
      const double* y = y_;
      for (int i = 0; i < N; ++i) tmp_[i] = y[i] + h * a21 * k1_[i];
      Rhs(t_ + c2 * h, tmp_, k2_);
      for (int i = 0; i < N; ++i) tmp_[i] = y[i] + h * (a31 * k1_[i] + a32 * k2_[i]);
      Rhs(t_ + c3 * h, tmp_, k3_);
      for (int i = 0; i < N; ++i) tmp_[i] = y[i] + h * (a41 * k1_[i] + a42 * k2_[i] + a43 * k3_[i]);
      Rhs(t_ + c4 * h, tmp_, k4_);
      for (int i = 0; i < N; ++i) {
        tmp_[i] = y[i] + h * (a51 * k1_[i] + a52 * k2_[i] + a53 * k3_[i] + a54 * k4_[i]);
      }
      Rhs(t_ + c5 * h, tmp_, k5_);
      for (int i = 0; i < N; ++i) {
        tmp_[i] = y[i] + h * (a61 * k1_[i] + a62 * k2_[i] + a63 * k3_[i] + a64 * k4_[i] +
                              a65 * k5_[i]);
      }
      Rhs(t_ + h, tmp_, k6_);
      for (int i = 0; i < N; ++i) {
        y1_[i] = y[i] + h * (a71 * k1_[i] + a73 * k3_[i] + a74 * k4_[i] + a75 * k5_[i] +
                             a76 * k6_[i]);
      }
      Rhs(t_ + h, y1_, k7_);
      for (int i = 0; i < N; ++i) {
        yi_[i] = h * (e1 * k1_[i] + e3 * k3_[i] + e4 * k4_[i] + e5 * k5_[i] + e6 * k6_[i] +
                      e7 * k7_[i]);
      }
      const double err = std::max(Norm(yi_, y_, y1_), 1e-10);
      if (err <= 1.0) {
        // Keep what the dense output needs; its coefficients are formed only if asked for.
        std::memcpy(y0_, y_, sizeof(y_));
        std::memcpy(f0_, k1_, sizeof(y_));
        h_last_ = h;
        t_old_ = t_;
        t_ = t_ + h;
        std::memcpy(y_, y1_, sizeof(y_));
        std::swap(k1_, k7_);
        dense_ready_ = false;
        ++steps_;
        const double factor =
            std::clamp(0.9 * std::pow(err, -0.2 + 0.75 * 0.04) * std::pow(err_old_, -0.04), 0.2,
                       10.0);
        err_old_ = std::max(err, 1e-4);
        h_ = h * (failures > 0 ? std::min(factor, 1.0) : factor);
        return true;
      }
      ++failures;
      h_ = h * std::max(0.2, 0.9 * std::pow(err, -0.2));
    }
  }
  void Dense() {
    // After the swap k1_ holds f(t_, y_) (the old k7), k7_ the old k1: use the kept copies.
    const double h = h_last_;
    for (int i = 0; i < N; ++i) {
      const double dy = y_[i] - y0_[i], bspl = h * f0_[i] - dy;
      r1_[i] = y0_[i];
      r2_[i] = dy;
      r3_[i] = bspl;
      r4_[i] = dy - h * k1_[i] - bspl;
      r5_[i] = h * (d1 * f0_[i] + d3 * k3_[i] + d4 * k4_[i] + d5 * k5_[i] + d6 * k6_[i] +
                    d7 * k1_[i]);
    }
    dense_ready_ = true;
  }
  void Interpolate(double t, double* y) {
    if (!dense_ready_) Dense();
    const double s = (t - t_old_) / h_last_, s1 = 1 - s;
    for (int i = 0; i < N; ++i) {
      y[i] = r1_[i] + s * (r2_[i] + s1 * (r3_[i] + s * (r4_[i] + s1 * r5_[i])));
    }
  }
  bool Changes(const double* ga, const double* gb, int i) const {
    if (ga[i] == 0) return false;
    if (gb[i] != 0 && (ga[i] < 0) == (gb[i] < 0)) return false;
    const int dir = ga[i] < 0 ? 1 : -1;
    return P::kDirections[i] == 0 || P::kDirections[i] == dir;
  }
  bool LocateRoot(double* t_root) {
    Guards(t_, y_, g_new_);
    bool any = false;
    for (int i = 0; i < NG; ++i) any = any || Changes(g_old_, g_new_, i);
    if (!any) {
      for (int i = 0; i < NG; ++i) {
        if (g_new_[i] != 0) g_old_[i] = g_new_[i];
      }
      return false;
    }
    double lo = t_old_, hi = t_;
    double* g_lo = g_old_;
    double* g_hi = g_new_;
    double* g_mid = g_mid_;
    const double tol = 100 * std::numeric_limits<double>::epsilon() *
                       std::max({std::abs(t_), std::abs(t_ - t_old_), 1.0});
    int side = 0;
    double alpha = 1.0;
    double ym[N];
    for (int iter = 0; iter < 200 && hi - lo > tol; ++iter) {
      double best = -1, t_mid = 0.5 * (lo + hi);
      for (int i = 0; i < NG; ++i) {
        if (!Changes(g_lo, g_hi, i)) continue;
        const double frac = g_hi[i] / (g_hi[i] - alpha * g_lo[i]);
        if (frac > best) {
          best = frac;
          t_mid = hi - frac * (hi - lo);
        }
      }
      t_mid = std::clamp(t_mid, lo + 0.1 * tol, hi - 0.1 * tol);
      Interpolate(t_mid, ym);
      Guards(t_mid, ym, g_mid);
      bool crossed = false;
      for (int i = 0; i < NG; ++i) crossed = crossed || Changes(g_lo, g_mid, i);
      if (crossed) {
        hi = t_mid;
        std::swap(g_hi, g_mid);
        alpha = side == 1 ? alpha * 0.5 : 1.0;
        side = 1;
      } else {
        lo = t_mid;
        std::swap(g_lo, g_mid);
        alpha = side == -1 ? alpha * 2.0 : 1.0;
        side = -1;
      }
    }
    for (int i = 0; i < NG; ++i) roots_[i] = Changes(g_lo, g_hi, i) ? 1 : 0;
    *t_root = hi;
    return true;
  }

  P& p_;
  double rtol_, atol_;
  double t_ = 0, t_old_ = 0, h_ = 0, h_last_ = 0, err_old_ = 1e-4;
  double y_[N], y0_[N], f0_[N], y1_[N], tmp_[N], yi_[N];
  double kbuf_[2][N];
  double* k1_ = kbuf_[0];
  double* k7_ = kbuf_[1];
  double k2_[N], k3_[N], k4_[N], k5_[N], k6_[N];
  double r1_[N], r2_[N], r3_[N], r4_[N], r5_[N];
  bool dense_ready_ = false;
  double g_old_[NG], g_new_[NG], g_mid_[NG];
  int roots_[NG];
  long steps_ = 0, rhs_ = 0, guards_ = 0;
};

template <class P>
class HandCvode {
 public:
  static constexpr int N = P::kN, NG = P::kNg;
  HandCvode(P* problem, double rtol, double atol) : p_(*problem) {
    SUNContext_Create(nullptr, &ctx_);
    y_ = N_VNew_Serial(N, ctx_);
    N_VConst(0.0, y_);
    mem_ = CVodeCreate(CV_ADAMS, ctx_);
    CVodeInit(mem_, &HandCvode::Rhs, 0.0, y_);
    CVodeSetUserData(mem_, this);
    CVodeSStolerances(mem_, rtol, atol);
    CVodeSetMaxNumSteps(mem_, 1000000);
    nls_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);
    CVodeSetNonlinearSolver(mem_, nls_);
    CVodeRootInit(mem_, NG, &HandCvode::Roots);
    int dirs[NG];
    for (int i = 0; i < NG; ++i) dirs[i] = P::kDirections[i];
    CVodeSetRootDirection(mem_, dirs);
    CVodeSetNoInactiveRootWarn(mem_);
  }
  ~HandCvode() {
    CVodeFree(&mem_);
    SUNNonlinSolFree(nls_);
    N_VDestroy(y_);
    SUNContext_Free(&ctx_);
  }
  HandCvode(const HandCvode&) = delete;
  HandCvode& operator=(const HandCvode&) = delete;

  // SUNDIALS options to try (stride_bench's option sweep): the largest Adams order (0: CVODE's
  // default 12), and the first step after every restart as a fraction of the last step taken
  // before it (0: CVODE's own estimate).
  void SetOptions(int max_order, double init_step_fraction) {
    if (max_order > 0) CVodeSetMaxOrd(mem_, max_order);
    init_fraction_ = init_step_fraction;
  }

  // Not inlined, so that a profiler counts the stride as one call (BENCHMARKS.md, QF).
  __attribute__((noinline)) bool Stride(const double* y0, double t_max, double* y_out,
                                        double* t_out, LoopCounters* c) {
    double* y = N_VGetArrayPointer(y_);
    std::memcpy(y, y0, sizeof(double) * N);
    double t = 0;
    int roots[NG];
    double h_last = 0;
    bool restart = true;
    long seen_steps = 0, seen_rhs = 0, seen_g = 0;  // counts since the last CVodeReInit
    while (true) {
      if (restart) {
        CVodeReInit(mem_, t, y_);
        if (init_fraction_ > 0) CVodeSetInitStep(mem_, h_last * init_fraction_);
        CVodeSetStopTime(mem_, t_max);
        seen_steps = seen_rhs = seen_g = 0;
      }
      const int flag = CVode(mem_, t_max, y_, &t, CV_NORMAL);
      long steps = 0, rhs = 0, g = 0;
      CVodeGetNumSteps(mem_, &steps);
      CVodeGetNumRhsEvals(mem_, &rhs);
      CVodeGetNumGEvals(mem_, &g);
      c->steps += steps - seen_steps;
      c->rhs += rhs - seen_rhs;
      c->guards += g - seen_g;
      seen_steps = steps;
      seen_rhs = rhs;
      seen_g = g;
      CVodeGetLastStep(mem_, &h_last);
      if (flag != CV_ROOT_RETURN) return false;
      CVodeGetRootInfo(mem_, roots);
      ++c->events;
      restart = !IsSmooth<P>(roots);
      if (p_.Jump(roots, t, y)) {
        std::memcpy(y_out, y, sizeof(double) * N);
        *t_out = t;
        return true;
      }
    }
  }

 private:
  static int Rhs(double t, N_Vector y, N_Vector f, void* user) {
    static_cast<HandCvode*>(user)->p_.Rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(f));
    return 0;
  }
  static int Roots(double t, N_Vector y, double* g, void* user) {
    static_cast<HandCvode*>(user)->p_.Guards(t, N_VGetArrayPointer(y), g);
    return 0;
  }
  P& p_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  void* mem_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
  double init_fraction_ = 0;
};

}  // namespace hybridgait::bench
