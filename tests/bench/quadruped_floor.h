// The Bounding Quadruped at its floor: an implementation of the model that shares no code with
// hybridgait (not its model, simulator or multibody layer), written the way one would write a
// single fast model by hand, for stride_bench's floor rows and quadruped_floor_test.
// - The dynamics terms (mass matrix, gravity and Coriolis forces, contact Jacobians and their
//   convective terms, foot heights) come from tools/gen_quadruped_floor.py, a sympy derivation
//   from the kinematics of models/bounding_quadruped/README.md, generated at build time into
//   quadruped_floor_terms.h.
// - The constrained dynamics of each contact phase are solved with the mass matrix's structure:
//   its leg block (alphaF, lF, alphaB, lB) is diagonal, so M^-1 costs a 3x3 Cholesky of the
//   Schur complement of that block; the contact forces then need a 2x2 or 4x4 Cholesky.
// - Floor is a problem for the loops of hand_loops.h (HandDopri5, HandCvode): the nine guards of
//   the model (touchdowns, lift-offs, the stride end, the four actuator-power kinks), its jump
//   maps, and Smooth(roots): a kink alone has no jump, so the loops continue through it instead of
//   restarting.
// Parameters and excitation are those of the model's defaults (Parameters below); the RHS
// allocates nothing.
#pragma once

#include <cmath>

namespace hybridgait::bench::quadruped_floor {

// The constants the generated terms read.
struct Constants {
  double m1, m2, m3, l1, l2, l3, r, j1, j2, j3, gx, gy;
};

// What the generated function fills: M = [[A, B], [B^T, diag(D)]] (A's upper triangle), h, the
// contact Jacobians' columns phi..lB of contact n (0 front, 1 back), row 0 horizontal, row 1
// vertical (their x and y columns are the identity), the convective terms b = dJ/dt dq, and the
// heights of the feet's lowest points.
struct Terms {
  double A[3][3], B[3][4], D[4], h[7];
  double J[2][2][5], b[2][2], height[2];
};

}  // namespace hybridgait::bench::quadruped_floor

#include "quadruped_floor_terms.h"

namespace hybridgait::bench::quadruped_floor {

// The model's parameters at their defaults (models/bounding_quadruped/README.md, section 3).
struct Parameters {
  double g = 1, l0 = 1, alphaF0 = 0, alphaB0 = 0, m1 = 0.70, m2 = 0.10, m3 = 0.05, l1 = 0.75,
         l2 = 0.25, l3 = 0.25, rFoot = 0.05, j1 = 0.4, j2 = 0.002, j3 = 0.002, kalpha = 5,
         balphaRat = 0.2, kl = 10, blRat = 0.2, strideFreq = 0.5;
  // Harmonics k = 1, 2 of the sine and cosine amplitudes of the actuators alphaF, lF, alphaB,
  // lB (higher harmonics are zero at the defaults).
  static constexpr int kHarmonics = 2;
  double sin_amp[4][kHarmonics] = {{0.12, 0.02}, {-0.03, -0.03}, {0.19, 0.04}, {-0.03, 0.01}};
  double cos_amp[4][kHarmonics] = {{-0.27, -0.03}, {0.05, 0.02}, {0.10, -0.02}, {-0.01, -0.02}};
};

// State order: x, dx, y, dy, phi, dphi, alphaF, dalphaF, lF, dlF, alphaB, dalphaB, lB, dlB, time,
// posWork. Discrete: phaseF, phaseB (1 stance, 2 flight).
constexpr int kN = 16;
constexpr int kTime = 14, kWork = 15;
constexpr double kLiftoff = 0.1;  // a stance foot lifts off when its normal force < -0.1

class Floor {
 public:
  static constexpr int kN = quadruped_floor::kN, kNg = 9;
  static constexpr int kDirections[kNg] = {1, 1, 1, 1, 1, 0, 0, 0, 0};

  explicit Floor(const Parameters& p = Parameters()) : p_(p) {
    k_ = {p.m1, p.m2, p.m3, p.l1, p.l2, p.l3, p.rFoot, p.j1, p.j2, p.j3, 0.0, -p.g};
    const double j_leg = p.j2 + p.m2 * p.l2 * p.l2 + p.j3 + p.m3 * (p.l0 - p.l3) * (p.l0 - p.l3);
    b_alpha_ = p.balphaRat * 2 * std::sqrt(p.kalpha * j_leg);
    b_l_ = p.blRat * 2 * std::sqrt(p.kl * p.m3);
    omega_ = 2 * M_PI * p.strideFreq;
    period_ = 1 / p.strideFreq;
  }

  void Reset() { stance_[0] = stance_[1] = false; }
  bool Stance(int leg) const { return stance_[leg]; }

  void Rhs(double /*t*/, const double* y, double* f) {
    Evaluate(y, &last_);
    for (int i = 0; i < kN; ++i) last_y_[i] = y[i];
    for (int i = 0; i < 7; ++i) {
      f[2 * i] = y[2 * i + 1];
      f[2 * i + 1] = last_.ddq[i];
    }
    f[kTime] = 1;
    double w = 0;
    for (int a = 0; a < 4; ++a) w += last_.power[a] > 0 ? last_.power[a] : 0;
    f[kWork] = w;
  }

  // Guards (inactive ones at -1, the pre-crossing side); the terms of the last flow call are
  // reused at the same state (a Dormand-Prince step's end is its last stage).
  void Guards(double /*t*/, const double* y, double* g) {
    const Eval* e = &last_;
    bool same = true;
    for (int i = 0; i < kN && same; ++i) same = y[i] == last_y_[i];
    if (!same) {
      Evaluate(y, &scratch_);
      e = &scratch_;
    }
    g[0] = stance_[0] ? -1.0 : -e->terms.height[0];
    g[1] = stance_[0] ? -e->lambda_y[0] - kLiftoff : -1.0;
    g[2] = stance_[1] ? -1.0 : -e->terms.height[1];
    g[3] = stance_[1] ? -e->lambda_y[1] - kLiftoff : -1.0;
    g[4] = !stance_[0] && !stance_[1] && y[kTime] > 0 ? y[kTime] - period_ : -1.0;
    for (int a = 0; a < 4; ++a) g[5 + a] = e->power[a];
  }

  // Only power kinks: the flow is continuous there and the state does not jump.
  static bool Smooth(const int* roots) {
    for (int i = 0; i < 5; ++i) {
      if (roots[i] != 0) return false;
    }
    return true;
  }

  // The jump maps of the guards with roots[i] != 0, in index order; true at the stride end.
  bool Jump(const int* roots, double /*t*/, double* y) {
    bool ends = false;
    for (int i = 0; i < kNg; ++i) {
      if (roots[i] == 0) continue;
      switch (i) {
        case 0:
        case 2: {  // touchdown: a plastic impact of this foot and a foot already in stance
          const int leg = i / 2;
          stance_[leg] = true;
          Impact(y);
          break;
        }
        case 1:
        case 3:
          stance_[i / 2] = false;
          break;
        case 4:
          y[kTime] -= period_;
          ends = true;
          break;
        default:
          break;
      }
    }
    return ends;
  }

  // The terms at one state: accelerations, vertical contact forces, actuator powers.
  struct Eval {
    Terms terms;
    double ddq[7];
    double lambda_y[2];
    double power[4];
  };
  void Evaluate(const double* y, Eval* e) const {
    double q[7], dq[7];
    for (int i = 0; i < 7; ++i) {
      q[i] = y[2 * i];
      dq[i] = y[2 * i + 1];
    }
    Terms& t = e->terms;
    GeneratedTerms(q, dq, k_, &t);
    // Series-elastic actuators: motor positions and rates from the Fourier excitation.
    const double ph = omega_ * y[kTime], s1 = std::sin(ph), c1 = std::cos(ph);
    double sk = s1, ck = c1, u[4] = {0, 0, 0, 0}, du[4] = {0, 0, 0, 0};
    for (int k = 1; k <= Parameters::kHarmonics; ++k) {
      for (int a = 0; a < 4; ++a) {
        const double sa = p_.sin_amp[a][k - 1], ca = p_.cos_amp[a][k - 1];
        u[a] += sa * sk + ca * ck;
        du[a] += k * omega_ * (sa * ck - ca * sk);
      }
      const double s_next = sk * c1 + ck * s1, c_next = ck * c1 - sk * s1;
      sk = s_next;
      ck = c_next;
    }
    const double rest[4] = {p_.alphaF0, p_.l0, p_.alphaB0, p_.l0};
    for (int a = 0; a < 4; ++a) {
      const double stiff = a % 2 == 0 ? p_.kalpha : p_.kl, damp = a % 2 == 0 ? b_alpha_ : b_l_;
      const double force = stiff * (rest[a] + u[a] - q[3 + a]) + damp * (du[a] - dq[3 + a]);
      t.h[3 + a] += force;
      e->power[a] = force * du[a];
    }
    Factor(t);
    // Unconstrained accelerations, then the closed contacts' forces.
    double a0[7];
    Solve(t, t.h, a0);
    e->lambda_y[0] = e->lambda_y[1] = 0;
    int rows[4][2];
    const int nc = ClosedRows(rows);
    for (int i = 0; i < 7; ++i) e->ddq[i] = a0[i];
    if (nc == 0) return;
    double Y[4][7], G[4][4], rhs[4] = {}, lam[4] = {};
    ContactSystem(t, rows, nc, Y, G);
    for (int c = 0; c < nc; ++c) {
      rhs[c] = -(Row(t, rows[c], a0) + t.b[rows[c][0]][rows[c][1]]);
    }
    Cholesky(G, nc, rhs, lam);
    for (int c = 0; c < nc; ++c) {
      for (int i = 0; i < 7; ++i) e->ddq[i] += Y[c][i] * lam[c];
      if (rows[c][1] == 1) e->lambda_y[rows[c][0]] = lam[c];
    }
  }

 private:
  // The rows (leg, component) of the closed contacts' constraints, front first; their number.
  int ClosedRows(int (*rows)[2]) const {
    int nc = 0;
    for (int leg = 0; leg < 2; ++leg) {
      for (int r = 0; stance_[leg] && r < 2; ++r, ++nc) {
        rows[nc][0] = leg;
        rows[nc][1] = r;
      }
    }
    return nc;
  }
  // J row (leg, r) times a 7-vector.
  static double Row(const Terms& t, const int* row, const double* v) {
    const double* j = t.J[row[0]][row[1]];
    return v[row[1]] + j[0] * v[2] + j[1] * v[3] + j[2] * v[4] + j[3] * v[5] + j[4] * v[6];
  }
  // D^-1 and the Cholesky factor L of S = A - B D^-1 B^T, for the solves that follow at the
  // same state.
  void Factor(const Terms& t) const {
    for (int i = 0; i < 4; ++i) dinv_[i] = 1 / t.D[i];
    double S[3][3];
    for (int i = 0; i < 3; ++i) {
      for (int k = i; k < 3; ++k) {
        double s = t.A[i][k];
        for (int m = 0; m < 4; ++m) s -= t.B[i][m] * dinv_[m] * t.B[k][m];
        S[i][k] = s;
      }
    }
    L_[0][0] = std::sqrt(S[0][0]);
    L_[1][0] = S[0][1] / L_[0][0];
    L_[2][0] = S[0][2] / L_[0][0];
    L_[1][1] = std::sqrt(S[1][1] - L_[1][0] * L_[1][0]);
    L_[2][1] = (S[1][2] - L_[2][0] * L_[1][0]) / L_[1][1];
    L_[2][2] = std::sqrt(S[2][2] - L_[2][0] * L_[2][0] - L_[2][1] * L_[2][1]);
  }
  // x = M^-1 r through the Schur complement of the diagonal leg block.
  void Solve(const Terms& t, const double* r, double* x) const {
    double ra[3];
    for (int i = 0; i < 3; ++i) {
      double s = r[i];
      for (int m = 0; m < 4; ++m) s -= t.B[i][m] * dinv_[m] * r[3 + m];
      ra[i] = s;
    }
    const double z0 = ra[0] / L_[0][0], z1 = (ra[1] - L_[1][0] * z0) / L_[1][1];
    const double z2 = (ra[2] - L_[2][0] * z0 - L_[2][1] * z1) / L_[2][2];
    x[2] = z2 / L_[2][2];
    x[1] = (z1 - L_[2][1] * x[2]) / L_[1][1];
    x[0] = (z0 - L_[1][0] * x[1] - L_[2][0] * x[2]) / L_[0][0];
    for (int m = 0; m < 4; ++m) {
      x[3 + m] = dinv_[m] * (r[3 + m] - t.B[0][m] * x[0] - t.B[1][m] * x[1] - t.B[2][m] * x[2]);
    }
  }
  // Y = M^-1 J^T (one row of Y per contact row) and G = J M^-1 J^T.
  void ContactSystem(const Terms& t, int (*rows)[2], int nc, double (*Y)[7],
                     double (*G)[4]) const {
    for (int c = 0; c < nc; ++c) {
      const double* j = t.J[rows[c][0]][rows[c][1]];
      const double col[7] = {rows[c][1] == 0 ? 1.0 : 0.0, rows[c][1] == 1 ? 1.0 : 0.0,
                             j[0], j[1], j[2], j[3], j[4]};
      Solve(t, col, Y[c]);
    }
    for (int c = 0; c < nc; ++c) {
      for (int d = 0; d <= c; ++d) G[c][d] = G[d][c] = Row(t, rows[c], Y[d]);
    }
  }
  // Solves G x = b (G symmetric positive definite, n <= 4) in place of a copy.
  static void Cholesky(double (*G)[4], int n, const double* b, double* x) {
    double L[4][4] = {}, z[4];
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k <= i; ++k) {
        double s = G[i][k];
        for (int m = 0; m < k; ++m) s -= L[i][m] * L[k][m];
        L[i][k] = i == k ? std::sqrt(s) : s / L[k][k];
      }
    }
    for (int i = 0; i < n; ++i) {
      double s = b[i];
      for (int m = 0; m < i; ++m) s -= L[i][m] * z[m];
      z[i] = s / L[i][i];
    }
    for (int i = n - 1; i >= 0; --i) {
      double s = z[i];
      for (int m = i + 1; m < n; ++m) s -= L[m][i] * x[m];
      x[i] = s / L[i][i];
    }
  }
  // Plastic impact of the closed contacts (Remy's map: every listed contact comes to rest):
  // dq+ = dq- - M^-1 J^T (J M^-1 J^T)^-1 J dq-.
  void Impact(double* y) {
    Eval e;
    Evaluate(y, &e);  // factors M at y; the accelerations are not used
    double dq[7];
    for (int i = 0; i < 7; ++i) dq[i] = y[2 * i + 1];
    int rows[4][2];
    const int nc = ClosedRows(rows);
    double Y[4][7], G[4][4], v[4] = {}, mu[4] = {};
    ContactSystem(e.terms, rows, nc, Y, G);
    for (int c = 0; c < nc; ++c) v[c] = Row(e.terms, rows[c], dq);
    Cholesky(G, nc, v, mu);
    for (int c = 0; c < nc; ++c) {
      for (int i = 0; i < 7; ++i) dq[i] -= Y[c][i] * mu[c];
    }
    for (int i = 0; i < 7; ++i) y[2 * i + 1] = dq[i];
    last_y_[0] = NAN;  // the cached terms belong to the pre-impact state
  }

  Parameters p_;
  Constants k_;
  double b_alpha_ = 0, b_l_ = 0, omega_ = 0, period_ = 0;
  bool stance_[2] = {false, false};
  Eval last_{}, scratch_{};
  double last_y_[kN] = {};
  mutable double dinv_[4] = {}, L_[3][3] = {};
};

}  // namespace hybridgait::bench::quadruped_floor
