// Hand-written right-hand sides and guards of the three benchmark models, written here without the
// multibody layer, for the hand-written comparison loops of stride_bench.cc:
// - simplest walker: Garcia et al.'s closed form (the same four lines as the model);
// - passive biped: the hand-derived closed form of M and h (models/passive_biped/README.md, the
//   equations of motion written out), M^-1 h by Cramer's rule;
// - bounding quadruped: the same mechanism's equations (bodies, Jacobians and dJ/dt dq of every
//   body and foot derived by hand, M = sum m J^T J + j r^T r, h = sum J^T m (g - dJ/dt dq) + tau,
//   the closed contacts' constraint forces by the Schur complement) in straightforward fixed-size
//   Eigen, with every parameter-dependent constant computed once per parameter vector. The
//   excitation (Fourier series of the motor positions) is the model's own code in both.
// Each is checked against the model through the library before it is timed (stride_bench.cc).
#pragma once

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "bounding_quadruped/bounding_quadruped.h"
#include "passive_biped/passive_biped.h"

namespace hybridgait::bench {

// ---- simplest walker: y = (theta, dtheta, phi, dphi), p = (slope) ----
struct HandWalker {
  static constexpr int kN = 4, kNg = 1;
  double slope = 0;
  void Rhs(double /*t*/, const double* y, double* f) const {
    const double s = std::sin(y[0] - slope), c = std::cos(y[0] - slope), sp = std::sin(y[2]);
    f[0] = y[1];
    f[1] = s;
    f[2] = y[3];
    f[3] = s + y[1] * y[1] * sp - c * sp;
  }
  // Heelstrike phi - 2 theta (rising), armed while theta < 0.
  void Guards(double /*t*/, const double* y, double* g) const {
    g[0] = y[0] < 0 ? y[2] - 2 * y[0] : -1.0;
  }
  static constexpr int kDirections[kNg] = {1};
};

// ---- passive biped: y = (gamma, dgamma, alpha, dalpha) ----
struct HandBiped {
  static constexpr int kN = 4, kNg = 1;
  double gx = 0, gy = 0, r = 0, rho = 0, m2 = 0, lx = 0, ly = 0, IL = 0, mt = 0;
  explicit HandBiped(const double* p) {
    namespace pb = passive_biped;
    gx = std::sin(p[pb::kSlope]);
    gy = -std::cos(p[pb::kSlope]);
    r = p[pb::kRFoot];
    rho = p[pb::kL0] - r;
    m2 = p[pb::kM2];
    lx = p[pb::kL2x];
    ly = p[pb::kL2y];
    IL = p[pb::kJ2] + m2 * (lx * lx + ly * ly);
    mt = p[pb::kM1] + 2 * m2;
  }
  void Rhs(double /*t*/, const double* y, double* dydt) const {
    const double gm = y[0], dg = y[1], al = y[2], da = y[3];
    const double sg = std::sin(gm), cg = std::cos(gm), st = std::sin(gm + al),
                 ct = std::cos(gm + al);
    // sin and cos of alpha from those of gamma and gamma + alpha (no third pair of libm calls).
    const double sa = st * cg - ct * sg, ca = ct * cg + st * sg;
    const double wx = -(r + rho * cg), wy = -rho * sg;
    const double d1x = lx * cg - ly * sg, d1y = lx * sg + ly * cg;
    const double d2x = lx * ct - ly * st, d2y = lx * st + ly * ct;
    const double w2 = r * r + 2 * r * rho * cg + rho * rho;
    const double wd1 = -r * (lx * cg - ly * sg) - rho * lx;
    const double wd2 = -r * (lx * ct - ly * st) - rho * (lx * ca - ly * sa);
    const double M00 = mt * w2 + 2 * m2 * (wd1 + wd2) + 2 * IL;
    const double M01 = m2 * wd2 + IL;
    const double M11 = IL;
    const double s_g = lx * sg + ly * cg, s_t = lx * st + ly * ct, s_a = lx * sa + ly * ca;
    const double h0 = mt * (gx * wx + gy * wy) + m2 * (gx * (d1x + d2x) + gy * (d1y + d2y)) +
                      mt * r * rho * sg * dg * dg - m2 * r * (s_g + s_t) * dg * dg -
                      m2 * (rho * s_a + r * s_t) * (da * da + 2 * dg * da);
    const double h1 = m2 * (gx * d2x + gy * d2y) + m2 * rho * s_a * dg * dg;
    const double det = M00 * M11 - M01 * M01;
    dydt[0] = dg;
    dydt[1] = (M11 * h0 - M01 * h1) / det;
    dydt[2] = da;
    dydt[3] = (M00 * h1 - M01 * h0) / det;
  }
  // Touchdown: -(swing-foot height) = -rho (cos gamma - cos(gamma + alpha)) rising, armed while
  // alpha > 0 (the model's default touchdown_height 0).
  void Guards(double /*t*/, const double* y, double* g) const {
    g[0] = y[2] > 0 ? -rho * (std::cos(y[0]) - std::cos(y[0] + y[2])) : -1.0;
  }
  static constexpr int kDirections[kNg] = {1};
};

// ---- bounding quadruped ----
class HandQuadruped {
 public:
  static constexpr int kN = bounding_quadruped::kNumStates, kNg = bounding_quadruped::kNumEvents;
  using V7 = Eigen::Matrix<double, 7, 1>;
  using M7 = Eigen::Matrix<double, 7, 7>;
  using J27 = Eigen::Matrix<double, 2, 7>;

  HandQuadruped(const BoundingQuadruped& model, const double* p) : model_(model), p_(p) {
    using namespace bounding_quadruped;
    m_[0] = p[kM1];
    m_[1] = m_[3] = p[kM2];
    m_[2] = m_[4] = p[kM3];
    j_[0] = p[kJ1];
    j_[1] = j_[3] = p[kJ2];
    j_[2] = j_[4] = p[kJ3];
    g_ = p[kG] * Eigen::Vector2d(std::sin(p[kSlope]), -std::cos(p[kSlope]));
    l1_ = p[kL1];
    l2_ = p[kL2];
    l3_ = p[kL3];
    r_ = p[kRFoot];
    ka_ = p[kKAlpha];
    kl_ = p[kKL];
    ba_ = HipDamping(p);
    bl_ = LegDamping(p);
    a0f_ = p[kAlphaF0];
    a0b_ = p[kAlphaB0];
    l0_ = p[kL0];
    period_ = 1.0 / model.excitation().Frequency(p);
  }

  // Accelerations and contact forces for the closed contacts `closed` (bit 0 front, 1 back);
  // also the actuator forces and motor rates (for the power integrand and guards).
  struct Terms {
    V7 ddq;
    Eigen::Vector2d lambda[2];
    double force[4], motor_rate[4];
    double height[2];
  };
  void Evaluate(const double* y, unsigned closed, Terms* out) const {
    using namespace bounding_quadruped;
    V7 q, dq;
    for (int i = 0; i < 7; ++i) {
      q[i] = y[kQ[static_cast<size_t>(i)]];
      dq[i] = y[kDQ[static_cast<size_t>(i)]];
    }
    double pos[4], vel[4];
    model_.excitation().Evaluate(y[kTime], p_, pos, vel);
    double* F = out->force;
    F[0] = ka_ * (a0f_ + pos[0] - q[3]) + ba_ * (vel[0] - dq[3]);
    F[1] = kl_ * (l0_ + pos[1] - q[4]) + bl_ * (vel[1] - dq[4]);
    F[2] = ka_ * (a0b_ + pos[2] - q[5]) + ba_ * (vel[2] - dq[5]);
    F[3] = kl_ * (l0_ + pos[3] - q[6]) + bl_ * (vel[3] - dq[6]);
    for (int a = 0; a < 4; ++a) out->motor_rate[a] = vel[a];

    const double sp = std::sin(q[2]), cp = std::cos(q[2]);
    const double dphi = dq[2];
    M7 M = M7::Zero();
    V7 h = V7::Zero();
    h[3] = F[0];
    h[4] = F[1];
    h[5] = F[2];
    h[6] = F[3];
    // Main body: position (x, y), angle phi.
    M(0, 0) += m_[0];
    M(1, 1) += m_[0];
    M(2, 2) += j_[0];
    h[0] += m_[0] * g_[0];
    h[1] += m_[0] * g_[1];
    J27 Jc[2];
    Eigen::Vector2d bias_c[2];
    for (int leg = 0; leg < 2; ++leg) {
      const int ia = leg == 0 ? 3 : 5, il = ia + 1;
      const double sign = leg == 0 ? 1.0 : -1.0;  // front hip at +l1 along the body, back at -l1
      const double th = q[ia] + q[2], dth = dq[ia] + dphi;
      const double st = std::sin(th), ct = std::cos(th);
      const Eigen::Vector2d e(st, -ct), n(ct, st);
      // Hip: c + sign l1 (cos phi, sin phi).
      J27 Jh = J27::Zero();
      Jh(0, 0) = 1;
      Jh(1, 1) = 1;
      Jh(0, 2) = -sign * l1_ * sp;
      Jh(1, 2) = sign * l1_ * cp;
      const Eigen::Vector2d bias_h = -sign * l1_ * dphi * dphi * Eigen::Vector2d(cp, sp);
      // A point at distance s from the hip along e; s = l2 (upper segment) or l - l3 (lower
      // segment) or l (foot centre).
      const auto point = [&](double s, bool on_leg_length, J27* J, Eigen::Vector2d* bias) {
        *J = Jh;
        J->col(2) += s * n;
        J->col(ia) += s * n;
        *bias = bias_h - s * dth * dth * e;
        if (on_leg_length) {
          J->col(il) += e;
          *bias += 2 * dq[il] * dth * n;
        }
      };
      for (int seg = 0; seg < 2; ++seg) {
        const int b = 1 + 2 * leg + seg;
        J27 J;
        Eigen::Vector2d bias;
        point(seg == 0 ? l2_ : q[il] - l3_, seg == 1, &J, &bias);
        M.noalias() += m_[b] * (J.transpose() * J);
        h.noalias() += J.transpose() * (m_[b] * (g_ - bias));
        // Angle th: its row has ones at phi and the leg angle.
        M(2, 2) += j_[b];
        M(2, ia) += j_[b];
        M(ia, 2) += j_[b];
        M(ia, ia) += j_[b];
      }
      J27 Jf;
      Eigen::Vector2d bf;
      point(q[il], true, &Jf, &bf);
      Jc[leg] = Jf;
      Jc[leg](0, 2) += r_;  // rolling disc: + r (rate of the foot's angle)
      Jc[leg](0, ia) += r_;
      bias_c[leg] = bf;
      out->height[leg] = q[1] + sign * l1_ * sp - q[il] * ct - r_;
    }
    Eigen::LLT<M7> llt(M);
    const V7 free = llt.solve(h);
    out->lambda[0].setZero();
    out->lambda[1].setZero();
    if (closed == 0) {
      out->ddq = free;
      return;
    }
    if (closed == 3) {
      Eigen::Matrix<double, 4, 7> A;
      A << Jc[0], Jc[1];
      Eigen::Vector4d rhs;
      rhs << -(Jc[0] * free + bias_c[0]), -(Jc[1] * free + bias_c[1]);
      const Eigen::Matrix<double, 7, 4> MinvAt = llt.solve(A.transpose());
      const Eigen::Matrix4d S = A * MinvAt;
      const Eigen::Vector4d lam = S.ldlt().solve(rhs);
      out->ddq = free + MinvAt * lam;
      out->lambda[0] = lam.head<2>();
      out->lambda[1] = lam.tail<2>();
      return;
    }
    const int c = closed == 1 ? 0 : 1;
    const Eigen::Matrix<double, 7, 2> MinvAt = llt.solve(Jc[c].transpose());
    const Eigen::Matrix2d S = Jc[c] * MinvAt;
    const Eigen::Vector2d lam = S.llt().solve(-(Jc[c] * free + bias_c[c]));
    out->ddq = free + MinvAt * lam;
    out->lambda[c] = lam;
  }

  static unsigned Closed(const double* z) {
    using namespace bounding_quadruped;
    return (z[kPhaseF] == kStance ? 1u : 0u) | (z[kPhaseB] == kStance ? 2u : 0u);
  }

  // The flow at (y, z); keeps the terms of the last call for the guards at the same state.
  void Rhs(double /*t*/, const double* y, const double* z, double* dydt) {
    using namespace bounding_quadruped;
    Evaluate(y, Closed(z), &last_);
    std::copy(y, y + kN, last_y_);
    for (int i = 0; i < 7; ++i) {
      dydt[kQ[static_cast<size_t>(i)]] = y[kDQ[static_cast<size_t>(i)]];
      dydt[kDQ[static_cast<size_t>(i)]] = last_.ddq[i];
    }
    dydt[kTime] = 1;
    double w = 0;
    for (int a = 0; a < 4; ++a) {
      const double power = last_.force[a] * last_.motor_rate[a];
      if (power > 0) w += power;
    }
    dydt[kPosWork] = w;
  }
  // Guards with activity folded in (inactive: -1, the pre-crossing side of a rising event; the
  // power events are always active). The terms of the last flow call are reused when y is the
  // same state (the end of a Dormand-Prince step is its last stage).
  void Guards(double /*t*/, const double* y, const double* z, double* g) {
    using namespace bounding_quadruped;
    const Terms* f = &last_;
    if (!std::equal(y, y + kN, last_y_)) {
      Evaluate(y, Closed(z), &scratch_);
      f = &scratch_;
    }
    const bool front_flight = z[kPhaseF] == kFlight, back_flight = z[kPhaseB] == kFlight;
    g[kFrontTouchdown] = front_flight ? -f->height[0] : -1.0;
    g[kBackTouchdown] = back_flight ? -f->height[1] : -1.0;
    g[kFrontLiftoff] = !front_flight ? -f->lambda[0][1] - kLiftoffForce : -1.0;
    g[kBackLiftoff] = !back_flight ? -f->lambda[1][1] - kLiftoffForce : -1.0;
    g[kStrideEnd] = front_flight && back_flight && y[kTime] > 0 ? y[kTime] - period_ : -1.0;
    for (int a = 0; a < 4; ++a) g[kPowerAlphaF + a] = f->force[a] * f->motor_rate[a];
  }
  static constexpr int kDirections[kNg] = {1, 1, 1, 1, 1, 0, 0, 0, 0};

 private:
  const BoundingQuadruped& model_;
  const double* p_;
  double m_[5], j_[5];
  Eigen::Vector2d g_;
  double l1_, l2_, l3_, r_, ka_, kl_, ba_, bl_, a0f_, a0b_, l0_, period_;
  Terms last_, scratch_;
  double last_y_[kN] = {};
};

}  // namespace hybridgait::bench
