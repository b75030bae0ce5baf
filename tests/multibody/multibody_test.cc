// The multibody layer on small mechanisms with closed-form references: mass-matrix properties,
// energy conservation, skew-symmetry of dM/dt - 2C, contact Jacobians and dJ/dt dq against finite
// differences, a rolling disk on an incline, a spring-damper pendulum, and impacts with
// complementarity (unique consistent contact set, released contacts separate).
#include "hybridgait/multibody/multibody.h"

#include <cmath>
#include <random>

#include <Eigen/LU>
#include <Eigen/QR>

#include <gtest/gtest.h>

#include "alloc_counter.h"

namespace hybridgait::multibody {
namespace {

// Double pendulum hanging from the origin, links of length l1, l2 with CoGs at c1, c2 and
// inertias j1, j2; a disk foot of radius r fixed to link 2 at its tip. Parameters unused.
struct DoublePendulum : Mechanism<2, 2, 1> {
  static constexpr double l1 = 1.1, c1 = 0.45, c2 = 0.6, l2 = 0.9, r = 0.3;
  void Inertias(const double*, BodyInertia* b) const {
    b[0] = {1.3, 0.07};
    b[1] = {0.8, 0.05};
  }
  Eigen::Vector2d Gravity(const double*) const { return {0.4, -9.81}; }
  template <typename S>
  void Bodies(const S* q, const double*, Pose<S>* b) const {
    const S t2 = q[0] + q[1];
    b[0].position = c1 * DownAxis(q[0]);
    b[0].angle = q[0];
    b[1].position = l1 * DownAxis(q[0]) + c2 * DownAxis(t2);
    b[1].angle = t2;
  }
  template <typename S>
  void Contacts(const S* q, const double*, ContactPoint<S>* c) const {
    c[0].centre = l1 * DownAxis(q[0]) + l2 * DownAxis(q[0] + q[1]);
    c[0].angle = q[0] + q[1];
    c[0].radius = r;
  }
};

// A free disk (x, y, theta) of radius r with one rolling contact.
struct Wheel : Mechanism<3, 1, 1> {
  static constexpr double m = 2.0, j = 0.3, r = 0.5;
  void Inertias(const double*, BodyInertia* b) const { b[0] = {m, j}; }
  Eigen::Vector2d Gravity(const double* p) const {
    return 9.81 * Eigen::Vector2d(std::sin(p[0]), -std::cos(p[0]));
  }
  template <typename S>
  void Bodies(const S* q, const double*, Pose<S>* b) const {
    b[0].position = Vec2<S>(q[0], q[1]);
    b[0].angle = q[2];
  }
  template <typename S>
  void Contacts(const S* q, const double*, ContactPoint<S>* c) const {
    c[0].centre = Vec2<S>(q[0], q[1]);
    c[0].angle = q[2];
    c[0].radius = r;
  }
};

// A free uniform bar (centre x, y, angle) of half-length L with point contacts at both ends.
struct Bar : Mechanism<3, 1, 2> {
  static constexpr double m = 1.5, L = 0.4;
  void Inertias(const double*, BodyInertia* b) const { b[0] = {m, m * L * L / 3}; }
  Eigen::Vector2d Gravity(const double*) const { return {0.0, -9.81}; }
  template <typename S>
  void Bodies(const S* q, const double*, Pose<S>* b) const {
    b[0].position = Vec2<S>(q[0], q[1]);
    b[0].angle = q[2];
  }
  template <typename S>
  void Contacts(const S* q, const double*, ContactPoint<S>* c) const {
    using std::cos;
    using std::sin;
    const Vec2<S> half(L * cos(q[2]), L * sin(q[2]));
    c[0].centre = Vec2<S>(q[0], q[1]) - half;
    c[1].centre = Vec2<S>(q[0], q[1]) + half;
    c[0].angle = c[1].angle = q[2];
    c[0].radius = c[1].radius = 0;
  }
};

// A pendulum (point mass m at distance l, inertia j) with a torsional spring k and damper d at the
// pivot, as generalized forces.
struct SpringPendulum : Mechanism<1, 1, 0> {
  static constexpr double m = 0.7, l = 0.8, j = 0.02, k = 3.0, d = 0.4;
  void Inertias(const double*, BodyInertia* b) const { b[0] = {m, j}; }
  Eigen::Vector2d Gravity(const double*) const { return {0.0, -9.81}; }
  template <typename S>
  void Bodies(const S* q, const double*, Pose<S>* b) const {
    b[0].position = l * DownAxis(q[0]);
    b[0].angle = q[0];
  }
  template <typename T>
  void GeneralizedForces(const T* q, const T* dq, const T*, const double*, T* tau) const {
    tau[0] = -k * q[0] - d * dq[0];
  }
};

template <class K>
Eigen::Matrix<double, K::kNq, 1> Random(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::Matrix<double, K::kNq, 1> v;
  for (int i = 0; i < K::kNq; ++i) v[i] = u(rng);
  return v;
}

TEST(Multibody, MassMatrixSymmetricPositiveDefiniteAndMatchesDynamics) {
  const Multibody<DoublePendulum> mb;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector2d q = Random<DoublePendulum>(rng, 3.0), dq = Random<DoublePendulum>(rng, 2.0);
    Eigen::Matrix2d M;
    Eigen::Vector2d h;
    mb.Dynamics(q.data(), dq.data(), nullptr, &M, &h);
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-15);
    // Positive definite (Sylvester's criterion for 2 x 2: both leading minors positive).
    EXPECT_GT(M(0, 0), 0.0);
    EXPECT_GT(M.determinant(), 0.0);
    EXPECT_LT((M - mb.MassMatrix(q.data(), nullptr)).cwiseAbs().maxCoeff(), 1e-15);
    // Closed form of the double pendulum (absolute angles t1 = q0, t2 = q0 + q1).
    const double t1 = q[0], t2 = q[0] + q[1], d1 = dq[0], d2 = dq[0] + dq[1];
    const double m1 = 1.3, j1 = 0.07, m2 = 0.8, j2 = 0.05, l1 = 1.1, c1 = 0.45, c2 = 0.6;
    const double a = m1 * c1 * c1 + j1 + m2 * l1 * l1, b = m2 * l1 * c2 * std::cos(t1 - t2),
                 c = m2 * c2 * c2 + j2;
    // In absolute angles: [a b; b c] dd(t) = forces; q = (t1, t2 - t1) maps by T = [1 0; 1 1].
    Eigen::Matrix2d Ma;
    Ma << a, b, b, c;
    Eigen::Matrix2d T;
    T << 1, 0, 1, 1;
    EXPECT_LT((M - T.transpose() * Ma * T).cwiseAbs().maxCoeff(), 1e-14);
    const double s = m2 * l1 * c2 * std::sin(t1 - t2);
    const double gx = 0.4, gy = -9.81;
    const Eigen::Vector2d ha(-s * d2 * d2 + (m1 * c1 + m2 * l1) * (gx * std::cos(t1) + gy * std::sin(t1)),
                             s * d1 * d1 + m2 * c2 * (gx * std::cos(t2) + gy * std::sin(t2)));
    EXPECT_LT((h - T.transpose() * ha).cwiseAbs().maxCoeff(), 1e-13);
  }
}

TEST(Multibody, DMdtMinusTwoCIsSkewSymmetric) {
  const Multibody<DoublePendulum> mb;
  std::mt19937 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector2d q = Random<DoublePendulum>(rng, 3.0), dq = Random<DoublePendulum>(rng, 2.0);
    const double eps = 1e-6;
    const Eigen::Vector2d qp = q + eps * dq, qm = q - eps * dq;
    const Eigen::Matrix2d dM =
        (mb.MassMatrix(qp.data(), nullptr) - mb.MassMatrix(qm.data(), nullptr)) / (2 * eps);
    const Eigen::Matrix2d C = mb.CoriolisMatrix(q.data(), dq.data(), nullptr);
    const Eigen::Matrix2d N = dM - 2 * C;
    EXPECT_LT((N + N.transpose()).cwiseAbs().maxCoeff(), 1e-8);
    // And -C dq is the velocity part of h: h(q, dq) - h(q, 0).
    Eigen::Matrix2d M;
    Eigen::Vector2d h, h0;
    const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
    mb.Dynamics(q.data(), dq.data(), nullptr, &M, &h);
    mb.Dynamics(q.data(), zero.data(), nullptr, &M, &h0);
    EXPECT_LT((h - h0 + C * dq).cwiseAbs().maxCoeff(), 1e-13);
    // Dynamics with a C pointer gives the same C, and the same M and h as without it.
    Eigen::Matrix2d M2, C2 = Eigen::Matrix2d::Constant(std::nan(""));
    Eigen::Vector2d h2;
    Multibody<DoublePendulum>::ContactKinematics<double> ck;
    mb.Dynamics(q.data(), dq.data(), nullptr, &M2, &h2, &ck, &C2);
    EXPECT_EQ(C2, C);
    EXPECT_EQ(M2, M);
    EXPECT_EQ(h2, h);
  }
}

TEST(Multibody, ContactJacobianAndBiasMatchFiniteDifferences) {
  const Multibody<DoublePendulum> mb;
  const DoublePendulum k;
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector2d q = Random<DoublePendulum>(rng, 3.0), dq = Random<DoublePendulum>(rng, 2.0);
    Multibody<DoublePendulum>::ContactKinematics<double> ck;
    mb.Contacts(q.data(), dq.data(), nullptr, &ck);
    // Rolling disk: J = d(centre)/dq + r [d(angle)/dq; 0]; by central differences of the author's
    // kinematics.
    const double eps = 1e-6;
    for (int i = 0; i < 2; ++i) {
      Eigen::Vector2d qp = q, qm = q;
      qp[i] += eps;
      qm[i] -= eps;
      ContactPoint<double> cp, cm;
      k.Contacts(qp.data(), nullptr, &cp);
      k.Contacts(qm.data(), nullptr, &cm);
      const Eigen::Vector2d col = (cp.centre - cm.centre) / (2 * eps) +
                                  DoublePendulum::r * Eigen::Vector2d((cp.angle - cm.angle) / (2 * eps), 0);
      EXPECT_LT((ck.jacobian[0].col(i) - col).cwiseAbs().maxCoeff(), 1e-9);
    }
    // dJ/dt dq = d/dt (J(q + t dq) dq) at t = 0.
    const Eigen::Vector2d qp = q + eps * dq, qm = q - eps * dq;
    Multibody<DoublePendulum>::ContactKinematics<double> kp, km;
    mb.ContactJacobians(qp.data(), nullptr, &kp);
    mb.ContactJacobians(qm.data(), nullptr, &km);
    const Eigen::Vector2d bias = (kp.jacobian[0] - km.jacobian[0]) * dq / (2 * eps);
    EXPECT_LT((ck.bias[0] - bias).cwiseAbs().maxCoeff(), 1e-8);
    // Position: bottom of the disk.
    ContactPoint<double> c;
    k.Contacts(q.data(), nullptr, &c);
    EXPECT_LT((ck.position[0] - (c.centre - Eigen::Vector2d(0, DoublePendulum::r))).norm(), 1e-15);
    EXPECT_NEAR(mb.ContactHeight(q.data(), nullptr, 0), ck.position[0][1], 1e-15);
  }
}

// Fixed-step classical Runge-Kutta for dy/dt = f(y).
template <int N, typename F>
Eigen::Matrix<double, N, 1> Rk4(F f, Eigen::Matrix<double, N, 1> y, double t_end, int steps) {
  const double dt = t_end / steps;
  for (int s = 0; s < steps; ++s) {
    const auto k1 = f(y);
    const auto k2 = f(y + 0.5 * dt * k1);
    const auto k3 = f(y + 0.5 * dt * k2);
    const auto k4 = f(y + dt * k3);
    y += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return y;
}

TEST(Multibody, EnergyConservedInPassiveFlow) {
  const Multibody<DoublePendulum> mb;
  auto f = [&](const Eigen::Vector4d& y) {
    Eigen::Vector2d ddq;
    EXPECT_EQ(mb.Accelerations(y.data(), y.data() + 2, nullptr, &ddq), SolveStatus::kOk);
    return Eigen::Vector4d(y[2], y[3], ddq[0], ddq[1]);
  };
  auto energy = [&](const Eigen::Vector4d& y) {
    return mb.KineticEnergy(y.data(), y.data() + 2, nullptr) + mb.PotentialEnergy(y.data(), nullptr);
  };
  const Eigen::Vector4d y0(1.0, -0.5, 0.3, 1.2);
  const Eigen::Vector4d y1 = Rk4<4>(f, y0, 2.0, 4000);
  // RK4 with dt = 5e-4 on a chaotic-ish double pendulum: energy error ~ dt^4 * O(100) ~ 1e-11.
  EXPECT_NEAR(energy(y1), energy(y0), 1e-9 * std::fabs(energy(y0)));
  EXPECT_GT((y1 - y0).norm(), 0.1);  // it moved
}

TEST(Multibody, SpringDamperPendulumMatchesClosedForm) {
  const Multibody<SpringPendulum> mb;
  using P = SpringPendulum;
  for (double th : {-1.0, 0.2, 2.5}) {
    for (double om : {-0.7, 0.0, 1.9}) {
      Eigen::Matrix<double, 1, 1> ddq;
      ASSERT_EQ(mb.Accelerations(&th, &om, nullptr, &ddq), SolveStatus::kOk);
      const double expect =
          (-P::m * 9.81 * P::l * std::sin(th) - P::k * th - P::d * om) / (P::m * P::l * P::l + P::j);
      EXPECT_NEAR(ddq[0], expect, 1e-13);
    }
  }
  // Exact derivatives through the layer with T = Jet: d(ddq)/d(dq) = -d / I.
  using J = ceres::Jet<double, 2>;
  const J th(0.4, 0), om(-0.3, 1);
  Eigen::Matrix<J, 1, 1> ddq;
  ASSERT_EQ(mb.Accelerations(&th, &om, nullptr, &ddq), SolveStatus::kOk);
  EXPECT_NEAR(ddq[0].v[1], -P::d / (P::m * P::l * P::l + P::j), 1e-14);
  EXPECT_NEAR(ddq[0].v[0], (-P::m * 9.81 * P::l * std::cos(0.4) - P::k) / (P::m * P::l * P::l + P::j),
              1e-13);
}

TEST(Multibody, RollingDiskOnInclineMatchesClosedForm) {
  const Multibody<Wheel> mb;
  const double slope = 0.3;
  const double q[3] = {0.2, Wheel::r, 0.7};
  const double dq[3] = {1.5, 0.0, -1.5 / Wheel::r};  // rolling: dx + r dtheta = 0
  Eigen::Vector3d ddq;
  Multibody<Wheel>::ContactVectors<double> lambda;
  ASSERT_EQ(mb.ConstrainedDynamics(q, dq, &slope, ContactSet::Of({0}), &ddq, &lambda),
            SolveStatus::kOk);
  const double a = 9.81 * std::sin(slope) / (1 + Wheel::j / (Wheel::m * Wheel::r * Wheel::r));
  EXPECT_NEAR(ddq[0], a, 1e-14);
  EXPECT_NEAR(ddq[1], 0, 1e-14);
  EXPECT_NEAR(ddq[2], -a / Wheel::r, 1e-14);
  EXPECT_NEAR(lambda[0][1], Wheel::m * 9.81 * std::cos(slope), 1e-13);  // normal force
  EXPECT_NEAR(lambda[0][0], Wheel::m * (a - 9.81 * std::sin(slope)), 1e-13);  // friction
  // Invalid contact set: a status, not an exception.
  EXPECT_EQ(mb.ConstrainedDynamics(q, dq, &slope, ContactSet::Of({1}), &ddq, &lambda),
            SolveStatus::kInvalidContactSet);
}

TEST(Multibody, ConstrainedDynamicsSatisfiesConstraintsAndEquationsOfMotion) {
  const Multibody<Bar> mb;
  const double q[3] = {0.1, 0.3, 0.4};
  const double dq[3] = {0.5, -0.2, 1.1};
  Eigen::Vector3d ddq;
  Multibody<Bar>::ContactVectors<double> lambda;
  ASSERT_EQ(mb.ConstrainedDynamics(q, dq, nullptr, ContactSet::Of({0}), &ddq, &lambda),
            SolveStatus::kOk);
  Eigen::Matrix3d M;
  Eigen::Vector3d h;
  Multibody<Bar>::ContactKinematics<double> ck;
  mb.Dynamics(q, dq, nullptr, &M, &h, &ck);
  EXPECT_LT((ck.jacobian[0] * ddq + ck.bias[0]).norm(), 1e-13);
  EXPECT_LT((M * ddq - h - ck.jacobian[0].transpose() * lambda[0]).norm(), 1e-13);
  EXPECT_EQ(lambda[1], Eigen::Vector2d::Zero());
}

// All sets S of the optional contacts and whether each satisfies complementarity, by brute force.
int CountConsistent(const Multibody<Bar>& mb, const double* q, const Eigen::Vector3d& dqm) {
  const Eigen::Matrix3d M = mb.MassMatrix(q, nullptr);
  Multibody<Bar>::ContactKinematics<double> ck;
  mb.ContactJacobians(q, nullptr, &ck);
  int consistent = 0;
  for (bool keep : {false, true}) {
    Eigen::MatrixXd A(keep ? 4 : 2, 3);
    A.topRows(2) = ck.jacobian[1];
    if (keep) A.bottomRows(2) = ck.jacobian[0];
    // Both ends down on a flat bar are redundant constraints: pseudo-inverse.
    const Eigen::MatrixXd S = A * M.inverse() * A.transpose();
    const Eigen::VectorXd L = -S.completeOrthogonalDecomposition().pseudoInverse() * A * dqm;
    const Eigen::Vector3d dqp = dqm + M.inverse() * A.transpose() * L;
    if (keep ? L[3] >= 0 : (ck.jacobian[0].row(1) * dqp)(0) >= 0) ++consistent;
  }
  return consistent;
}

TEST(Multibody, ImpactComplementarityReleasesPullingContactsWhichSeparate) {
  const Multibody<Bar> mb;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int kept = 0, released = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // Bar lying flat on the ground; end 0 was on the ground, end 1 strikes.
    const double q[3] = {0.0, 0.0, 0.0};
    Eigen::Vector3d dqm(u(rng), u(rng), u(rng));
    Multibody<Bar>::ContactKinematics<double> ck;
    mb.ContactJacobians(q, nullptr, &ck);
    if ((ck.jacobian[1].row(1) * dqm)(0) >= 0) continue;  // end 1 must approach
    Multibody<Bar>::ImpactResult<double> r;
    ASSERT_EQ(mb.Impact(q, dqm.data(), nullptr, ContactSet::Of({1}), ContactSet::Of({0}), &r),
              ImpactStatus::kOk);
    EXPECT_EQ(CountConsistent(mb, q, dqm), 1);  // the complementarity problem has one solution
    EXPECT_LT((ck.jacobian[1] * r.dq_plus).norm(), 1e-14);  // striking end at rest
    if (r.closed_after.contains(0)) {
      ++kept;
      EXPECT_GE(r.impulse[0][1], 0.0);
      EXPECT_LT((ck.jacobian[0] * r.dq_plus).norm(), 1e-14);
    } else {
      ++released;
      EXPECT_EQ(r.impulse[0], Eigen::Vector2d::Zero());
      EXPECT_GE((ck.jacobian[0].row(1) * r.dq_plus)(0), -1e-14);  // separates
    }
    // Angular momentum about the striking point is conserved when end 0 carries no impulse.
    if (!r.closed_after.contains(0)) {
      const Vec2<double> point = ck.position[1];
      EXPECT_NEAR(mb.AngularMomentum(q, r.dq_plus.data(), nullptr, point),
                  mb.AngularMomentum(q, dqm.data(), nullptr, point), 1e-14);
    }
  }
  EXPECT_GT(kept, 10);
  EXPECT_GT(released, 10);

  // The classical case: a bar pivoting about end 0 falls flat; end 0 must stay (else it would be
  // pushed into the ground) and the bar stops.
  const double q[3] = {0.0, 0.0, 0.0};
  const double w = -2.0;  // clockwise about end 0 at (-L, 0): centre velocity (0, w L)
  const double dqm[3] = {0.0, w * Bar::L, w};
  Multibody<Bar>::ImpactResult<double> r;
  ASSERT_EQ(mb.Impact(q, dqm, nullptr, ContactSet::Of({1}), ContactSet::Of({0}), &r),
            ImpactStatus::kOk);
  EXPECT_TRUE(r.closed_after.contains(0));
  EXPECT_LT(r.dq_plus.norm(), 1e-14);
  // Without complementarity (end 0 not declared closed before) it would be driven into the ground.
  ASSERT_EQ(mb.Impact(q, dqm, nullptr, ContactSet::Of({1}), ContactSet(), &r), ImpactStatus::kOk);
  Multibody<Bar>::ContactKinematics<double> ck;
  mb.ContactJacobians(q, nullptr, &ck);
  EXPECT_LT((ck.jacobian[0].row(1) * r.dq_plus)(0), -0.1);
}

// A mechanism whose second coordinate moves nothing: M is singular.
struct Idle : Mechanism<2, 1, 0> {
  void Inertias(const double*, BodyInertia* b) const { b[0] = {1.0, 0.1}; }
  Eigen::Vector2d Gravity(const double*) const { return {0.0, -9.81}; }
  template <typename S>
  void Bodies(const S* q, const double*, Pose<S>* b) const {
    b[0].position = DownAxis(q[0]);
    b[0].angle = q[0];
  }
};

TEST(Multibody, StateDerivativeGathersAndScattersAndReportsSingularMassMatrices) {
  // y = (dq1, q0, q1, dq0): any layout; the closed form for two coordinates and the Cholesky
  // path agree (the wheel has three).
  const Multibody<DoublePendulum> mb;
  const double q[2] = {0.4, -0.7}, dq[2] = {1.1, 0.3};
  const double y[4] = {dq[1], q[0], q[1], dq[0]};
  double dydt[4];
  ASSERT_EQ(mb.StateDerivative(y, {1, 2}, {3, 0}, nullptr, dydt), SolveStatus::kOk);
  Eigen::Vector2d ddq;
  ASSERT_EQ(mb.Accelerations(q, dq, nullptr, &ddq), SolveStatus::kOk);
  Eigen::Matrix2d M;
  Eigen::Vector2d h;
  mb.Dynamics(q, dq, nullptr, &M, &h);
  EXPECT_LT((M * ddq - h).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_EQ(dydt[1], dq[0]);
  EXPECT_EQ(dydt[2], dq[1]);
  EXPECT_EQ(dydt[3], ddq[0]);
  EXPECT_EQ(dydt[0], ddq[1]);
  const Multibody<Wheel> wheel;
  const double p[1] = {0.1}, wq[3] = {0.2, 0.5, 0.3}, wdq[3] = {0.4, -0.2, 1.0};
  Eigen::Vector3d wddq;
  ASSERT_EQ(wheel.Accelerations(wq, wdq, p, &wddq), SolveStatus::kOk);
  EXPECT_NEAR(wddq[0], 9.81 * std::sin(0.1), 1e-12);  // a free disk falls with gravity
  EXPECT_NEAR(wddq[1], -9.81 * std::cos(0.1), 1e-12);
  EXPECT_NEAR(wddq[2], 0.0, 1e-12);
  const Multibody<Idle> idle;
  EXPECT_EQ(idle.StateDerivative(y, {1, 2}, {3, 0}, nullptr, dydt), SolveStatus::kSingular);
  EXPECT_TRUE(std::isnan(dydt[3]) && std::isnan(dydt[0]));
}

// Each status's one name table gives ToString, parsing and the known names, and they agree with
// the names messages and documents have always printed.
TEST(Multibody, StatusNameTablesRoundTrip) {
  for (SolveStatus v : {SolveStatus::kOk, SolveStatus::kSingular, SolveStatus::kInvalidContactSet}) {
    EXPECT_EQ(kSolveStatuses.Parse(ToString(v)), v);
  }
  EXPECT_EQ(kSolveStatuses.Known(), "ok, singular, invalid_contact_set");
  for (ImpactStatus v : {ImpactStatus::kOk, ImpactStatus::kSingular, ImpactStatus::kNoConsistentSet,
                         ImpactStatus::kInvalidContactSet}) {
    EXPECT_EQ(kImpactStatuses.Parse(ToString(v)), v);
  }
  EXPECT_EQ(kImpactStatuses.Known(), "ok, singular, no_consistent_set, invalid_contact_set");
  EXPECT_STREQ(ToString(static_cast<ImpactStatus>(9)), "unknown");
  EXPECT_THROW(kSolveStatuses.Parse("Singular"), UnknownName);
}

TEST(Multibody, StatusNamesAndNoAllocation) {
  EXPECT_STREQ(ToString(ImpactStatus::kNoConsistentSet), "no_consistent_set");
  EXPECT_STREQ(ToString(SolveStatus::kSingular), "singular");
  if (!hybridgait::testing::AllocationCounter::Available()) GTEST_SKIP();
  const Multibody<Bar> mb;
  const double q[3] = {0.0, 0.0, 0.0}, dqm[3] = {0.1, -0.5, 0.3};
  Multibody<Bar>::ImpactResult<double> r;
  Eigen::Vector3d ddq;
  Multibody<Bar>::ContactVectors<double> lambda;
  hybridgait::testing::AllocationCounter counter;
  mb.Impact(q, dqm, nullptr, ContactSet::Of({1}), ContactSet::Of({0}), &r);
  mb.ConstrainedDynamics(q, dqm, nullptr, ContactSet::Of({0, 1}), &ddq, &lambda);
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace hybridgait::multibody
