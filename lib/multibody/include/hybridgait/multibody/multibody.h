// Planar multibody dynamics from templated kinematics: mass matrix, generalized forces, contact
// kinematics, constrained dynamics and the perfectly inelastic impact map with complementarity.
//
// Multibody<K> wraps a mechanism K (see mechanism.h: the author writes only the pose of every
// body's centre of gravity, masses and inertias, gravity, contact disks and optional generalized
// forces, as functions of the generalized coordinates q). Everything else is derived by automatic
// differentiation: the kinematics are evaluated once with the scalar Taylor2<T, NQ> (taylor2.h)
// seeded with q and dq, which carries every quantity's value, its gradient w.r.t. q and its first
// and second derivatives along q + dq t. From one such pass, for every body position and angle and
// every contact, the layer reads the value, the Jacobian row d/dq and the second directional
// derivative dq^T (d^2/dq^2) dq. The Coriolis matrix, which needs the rows (d^2/dq^2) dq as well,
// comes from a separate pass with the nested Jet Jet<Jet<T, 1>, NQ>.
//
// Equations (Remy, Buffinton, Siegwart, "A MATLAB framework for gait creation", IROS 2011; the
// seed paper, eqs. 1.5-1.8). For body b with centre-of-gravity Jacobian J_b (2 x NQ), orientation
// row r_b (1 x NQ), mass m_b and inertia j_b:
//   M(q)     = sum_b m_b J_b^T J_b + j_b r_b^T r_b
//   h(q, dq) = sum_b m_b J_b^T (g - dJ_b/dt dq) - j_b r_b^T (dr_b/dt dq) + tau(q, dq)
//            = -C(q, dq) dq - dV/dq + tau,  C = sum_b m_b J_b^T dJ_b/dt + j_b r_b^T dr_b/dt
// (projected Newton-Euler equations; in the plane there is no gyroscopic term). With this C,
// dM/dt - 2C is skew-symmetric. The equations of motion are M ddq = h + sum_c J_c^T lambda_c, where
// lambda_c is the ground's force on contact c (x: tangential, y: normal).
//
// T is double or ceres::Jet<double, N> (for exact derivatives of a flow or jump map built with
// this layer); q, dq and results are in T, parameters p are plain doubles. No function allocates
// memory, logs or throws; numerical outcomes are status values.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <ceres/jet.h>

#include "hybridgait/core/name_table.h"
#include "hybridgait/core/scalar.h"
#include "hybridgait/multibody/block_solve.h"
#include "hybridgait/multibody/generated.h"
#include "hybridgait/multibody/mechanism.h"
#include "hybridgait/multibody/nested_jet.h"
#include "hybridgait/multibody/taylor2.h"

namespace hybridgait::multibody {

enum class SolveStatus {
  kOk,
  kSingular,           // M is not positive definite, or the closed contacts' constraints conflict
  kInvalidContactSet,  // the set names a contact index >= NC
};
inline constexpr NamedValue<SolveStatus> kSolveStatusNames[] = {
    {SolveStatus::kOk, "ok"},
    {SolveStatus::kSingular, "singular"},
    {SolveStatus::kInvalidContactSet, "invalid_contact_set"},
};
inline constexpr NameTable<SolveStatus> kSolveStatuses{"solve status", kSolveStatusNames};
const char* ToString(SolveStatus s);  // kSolveStatuses' name

enum class ImpactStatus {
  kOk,
  kSingular,             // M is not positive definite, or no candidate set's constraints can be met
  kNoConsistentSet,      // no contact set satisfies the complementarity conditions (numerically)
  kInvalidContactSet,    // a set names a contact index >= NC
};
inline constexpr NamedValue<ImpactStatus> kImpactStatusNames[] = {
    {ImpactStatus::kOk, "ok"},
    {ImpactStatus::kSingular, "singular"},
    {ImpactStatus::kNoConsistentSet, "no_consistent_set"},
    {ImpactStatus::kInvalidContactSet, "invalid_contact_set"},
};
inline constexpr NameTable<ImpactStatus> kImpactStatuses{"impact status", kImpactStatusNames};
const char* ToString(ImpactStatus s);  // kImpactStatuses' name

// Relative tolerance of the complementarity checks of Impact(): an impulse counts as pushing if
// Lambda_y >= -tol * scale, a released contact as separating if its normal velocity is >= -tol *
// scale, with scale the largest pre-impact contact-point speed (resp. impulse) of the problem.
inline constexpr double kComplementarityTolerance = 1e-10;

// Whether mechanism M provides the optional Kinematics(q, p, bodies, contacts) that evaluates
// bodies and contacts together (mechanism.h).
template <class M, class S, class = void>
struct HasKinematics : std::false_type {};
template <class M, class S>
struct HasKinematics<M, S,
                     std::void_t<decltype(std::declval<const M&>().Kinematics(
                         std::declval<const S*>(), std::declval<const double*>(),
                         std::declval<Pose<S>*>(), std::declval<ContactPoint<S>*>()))>>
    : std::true_type {};

// Whether mechanism M declares the coordinates of a diagonal block of its mass matrix
// (K::kDiagonalMassBlock, mechanism.h).
template <class M, class = void>
struct HasDiagonalMassBlock : std::false_type {};
template <class M>
struct HasDiagonalMassBlock<M, std::void_t<decltype(M::kDiagonalMassBlock)>> : std::true_type {};

// Whether T is ceres::Jet<double, N> (the scalar of the exact Jacobians; generated code has a path
// for it).
template <class T>
struct IsDoubleJet : std::false_type {};
template <int N>
struct IsDoubleJet<ceres::Jet<double, N>> : std::true_type {};

// Whether a mass or inertia is zero (its terms are skipped); overloaded by the code generator's
// symbolic scalar.
inline bool IsZeroCoefficient(double x) { return x == 0; }

template <class K>
class Multibody {
 public:
  static constexpr int kNq = K::kNq;
  static constexpr int kNb = K::kNb;
  static constexpr int kNc = K::kNc;
  template <typename T>
  using VectorQ = Eigen::Matrix<T, kNq, 1>;
  template <typename T>
  using MatrixQ = Eigen::Matrix<T, kNq, kNq>;
  template <typename T>
  using ContactJacobian = Eigen::Matrix<T, 2, kNq>;
  template <typename T>
  using ContactVectors = std::array<Vec2<T>, kNc>;

  // Scalars the kinematics are evaluated with.
  template <typename T>
  using FirstOrder = ceres::Jet<T, kNq>;  // derivatives w.r.t. q
  template <typename T>
  using SecondOrder = Taylor2<T, kNq>;  // w.r.t. q, and twice along dq
  template <typename T>
  using NestedSecondOrder = ceres::Jet<ceres::Jet<T, 1>, kNq>;  // for C only

  // Kinematics of every contact: position of the contact point (bottom of the disk) [length], its
  // Jacobian J_c (velocity of the material point there = J_c dq) and dJ_c/dt dq [length/time^2].
  template <typename T>
  struct ContactKinematics {
    ContactVectors<T> position;
    std::array<ContactJacobian<T>, kNc> jacobian;
    ContactVectors<T> bias;  // dJ/dt dq; zero-filled by functions that compute only J
  };

  // Position, velocity, orientation and angular velocity of a body's centre of gravity.
  template <typename T>
  struct BodyMotion {
    Vec2<T> position;
    Vec2<T> velocity;
    T angle;
    T angular_velocity;
  };

  template <typename T>
  struct ImpactResult {
    ImpactStatus status = ImpactStatus::kOk;
    VectorQ<T> dq_plus;       // post-impact generalized velocities
    ContactVectors<T> impulse;  // Lambda of every contact [force * time]; zero for open contacts
    ContactSet closed_after;  // contacts held at rest by the impact
  };

  explicit Multibody(K mechanism = K{}) : k_(std::move(mechanism)) {}
  const K& mechanism() const { return k_; }

  // ---- Dynamics ----

  // M(q) and h(q, dq) in one pass of the kinematics with Taylor2 (taylor2.h); optionally also the
  // contact kinematics (with dJ/dt dq) and the Coriolis matrix C(q, dq) (pass nullptr to skip
  // them; C costs a second pass with nested Jets). `u`: the mechanism's K::kNu inputs to its
  // generalized forces (nullptr: none, or all zero).
  // A literal nullptr for C selects this overload, which does not instantiate the nested-Jet pass
  // at all (for T = ceres::Jet that pass is a triply nested Jet, much of a model's compile time).
  template <typename T>
  void Dynamics(const T* q, const T* dq, const double* p, MatrixQ<T>* M, VectorQ<T>* h,
                ContactKinematics<T>* contacts = nullptr, std::nullptr_t /*C*/ = nullptr,
                const T* u = nullptr) const {
    if constexpr (std::is_same_v<T, double>) {
      DynamicsDouble(q, dq, p, M, h, contacts, u);
    } else if constexpr (kGenerated && IsDoubleJet<T>::value) {
      DynamicsJet(q, dq, p, M, h, contacts, u);
    } else {
      SecondOrderTerms<T>(q, dq, p, M, h, contacts, u);
    }
  }
  // The same with C a pointer (C is computed when it is not null).
  template <typename T>
  void Dynamics(const T* q, const T* dq, const double* p, MatrixQ<T>* M, VectorQ<T>* h,
                ContactKinematics<T>* contacts, MatrixQ<T>* C, const T* u = nullptr) const {
    Dynamics<T>(q, dq, p, M, h, contacts, nullptr, u);
    if (C) *C = Coriolis(q, dq, p);
  }

  // Dynamics through the generic Taylor2 evaluation of the kinematics, also where generated code
  // exists (generated.h; for double and for ceres::Jet<double, N>): for checks of the generated
  // code.
  template <typename T>
  void GenericDynamics(const T* q, const T* dq, const double* p, MatrixQ<T>* M, VectorQ<T>* h,
                       ContactKinematics<T>* contacts = nullptr, const T* u = nullptr) const {
    SecondOrderTerms<T>(q, dq, p, M, h, contacts, u);
  }
  // Whether Dynamics for double runs code generated from K (generated.h).
  static constexpr bool kGenerated = GeneratedDynamics<K>::kAvailable;
  // Whether the double-precision constrained dynamics solve through K's diagonal mass block
  // (block_solve.h) instead of a Cholesky factorization of all of M.
  static constexpr bool kBlockSolve = HasDiagonalMassBlock<K>::value;

  // The constrained dynamics of ConstrainedDynamics through a Cholesky factorization of all of M
  // (for checks of the block solve; the Jet path always takes it).
  template <typename T>
  SolveStatus DenseConstrainedDynamics(const T* q, const T* dq, const double* p,
                                       ContactSet closed, VectorQ<T>* ddq,
                                       ContactVectors<T>* lambda, const T* u = nullptr) const {
    MatrixQ<T> M;
    VectorQ<T> h;
    ContactKinematics<T> ck;
    if (!ConstrainedTerms(q, dq, p, closed, u, ddq, lambda, &M, &h, &ck)) {
      return SolveStatus::kInvalidContactSet;
    }
    return DenseSolve(M, h, ck, closed, ddq, lambda);
  }

  // The assembly of M and h (without generalized forces) from the bodies' Taylor2 poses, and of the
  // contact kinematics from the contacts' Taylor2 poses; C is double here and the generator's
  // symbolic scalar at build time (lib/multibody/codegen), so both compute the same way.
  template <typename T, typename C>
  static void AssembleMassAndBias(const Pose<SecondOrder<T>>* poses, const C* mass,
                                  const C* inertia, const C* g, MatrixQ<T>* M, VectorQ<T>* h) {
    // Upper triangle of M and all of h, element by element (cheaper than small Eigen products
    // for the 2 x NQ body Jacobians), then M mirrored. Summed in locals: through the output
    // pointers every += would be a load and a store (they might alias).
    MatrixQ<T> Ml;
    VectorQ<T> hl;
    for (int r = 0; r < kNq; ++r) {
      hl[r] = T(0.0);
      for (int c = 0; c < kNq; ++c) Ml(r, c) = T(0.0);
    }
    for (int b = 0; b < kNb; ++b) {
      const C& m = mass[b];
      const C& j = inertia[b];
      const SecondOrder<T>& x = poses[b].position[0];
      const SecondOrder<T>& y = poses[b].position[1];
      const SecondOrder<T>& th = poses[b].angle;
      // Gravity minus the velocity-product part of the acceleration, dq^T (d^2 x_b / dq^2) dq.
      const T fx = m * (g[0] - x.dd), fy = m * (g[1] - y.dd);
      for (int r = 0; r < kNq; ++r) {
        const T mx = m * x.g[r], my = m * y.g[r];
        for (int c = r; c < kNq; ++c) Ml(r, c) += mx * x.g[c] + my * y.g[c];
        hl[r] += x.g[r] * fx + y.g[r] * fy;
      }
      if (!IsZeroCoefficient(j)) {
        for (int r = 0; r < kNq; ++r) {
          const T jr = j * th.g[r];
          for (int c = r; c < kNq; ++c) Ml(r, c) += jr * th.g[c];
          hl[r] -= jr * th.dd;
        }
      }
    }
    for (int r = 1; r < kNq; ++r) {
      for (int c = 0; c < r; ++c) Ml(r, c) = Ml(c, r);
    }
    *M = Ml;
    *h = hl;
  }
  template <typename T, typename C>
  static void AssembleContacts(const ContactPoint<SecondOrder<T>>* cp, const C* radius,
                               ContactKinematics<T>* contacts) {
    for (int c = 0; c < kNc; ++c) {
      // Material point at the bottom of the disk: centre velocity + omega x (0, -r).
      const C& r = radius[c];
      for (int k = 0; k < kNq; ++k) {
        contacts->jacobian[c](0, k) = cp[c].centre[0].g[k] + r * cp[c].angle.g[k];
        contacts->jacobian[c](1, k) = cp[c].centre[1].g[k];
      }
      contacts->position[c] = Vec2<T>(cp[c].centre[0].a, cp[c].centre[1].a - T(r));
      contacts->bias[c] = Vec2<T>(cp[c].centre[0].dd + r * cp[c].angle.dd, cp[c].centre[1].dd);
    }
  }

  // M(q) only (first-order pass).
  template <typename T>
  MatrixQ<T> MassMatrix(const T* q, const double* p) const {
    MatrixQ<T> M;
    FirstOrderTerms<T>(q, p, &M, nullptr);
    return M;
  }

  // Coriolis matrix C(q, dq) with -C dq the velocity part of h and dM/dt - 2C skew-symmetric.
  template <typename T>
  MatrixQ<T> CoriolisMatrix(const T* q, const T* dq, const double* p) const {
    return Coriolis(q, dq, p);
  }

  // Unconstrained accelerations ddq = M^-1 h (Cholesky; closed form for two coordinates).
  // Returns kSingular (and NaN accelerations) if M is not positive definite.
  template <typename T>
  SolveStatus Accelerations(const T* q, const T* dq, const double* p, VectorQ<T>* ddq,
                            const T* u = nullptr) const {
    MatrixQ<T> M;
    VectorQ<T> h;
    Dynamics<T>(q, dq, p, &M, &h, nullptr, nullptr, u);
    if constexpr (kNq == 2) {
      const T det = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0);
      if (!(ScalarValue(M(0, 0)) > 0 && ScalarValue(det) > 0)) {
        ddq->setConstant(T(std::nan("")));
        return SolveStatus::kSingular;
      }
      (*ddq)[0] = (M(1, 1) * h[0] - M(0, 1) * h[1]) / det;
      (*ddq)[1] = (M(0, 0) * h[1] - M(1, 0) * h[0]) / det;
      return SolveStatus::kOk;
    } else {
      Eigen::LLT<MatrixQ<T>> llt(M);
      if (llt.info() != Eigen::Success) {
        ddq->setConstant(T(std::nan("")));
        return SolveStatus::kSingular;
      }
      *ddq = llt.solve(h);
      return SolveStatus::kOk;
    }
  }

  // The flow of a model whose continuous state y holds q and dq, coordinate i at y[q_index[i]]
  // and its rate at y[dq_index[i]]: writes dy/dt (dq, and ddq = M^-1 h). On kSingular the rates
  // of dq are NaN, which the simulator reports as a non-finite state.
  template <typename T>
  SolveStatus StateDerivative(const T* y, const std::array<int, kNq>& q_index,
                              const std::array<int, kNq>& dq_index, const double* p,
                              T* dydt) const {
    std::array<T, kNq> q, dq;
    for (int i = 0; i < kNq; ++i) {
      q[i] = y[q_index[i]];
      dq[i] = y[dq_index[i]];
    }
    VectorQ<T> ddq;
    const SolveStatus status = Accelerations(q.data(), dq.data(), p, &ddq);
    for (int i = 0; i < kNq; ++i) {
      dydt[q_index[i]] = dq[i];
      dydt[dq_index[i]] = ddq[i];
    }
    return status;
  }

  // Constrained dynamics with the contacts in `closed` held at rest (no slipping, no lift-off):
  //   M ddq = h + sum_{c in closed} J_c^T lambda_c,   J_c ddq + dJ_c/dt dq = 0.
  // Writes ddq and the contact forces lambda (the ground's force on each contact [force]; zero
  // for open contacts); `u` as for Dynamics. A closed contact whose lambda_y becomes negative wants to lift off: use it
  // as a lift-off event function. On failure ddq and lambda are NaN.
  template <typename T>
  SolveStatus ConstrainedDynamics(const T* q, const T* dq, const double* p, ContactSet closed,
                                  VectorQ<T>* ddq, ContactVectors<T>* lambda,
                                  const T* u = nullptr) const {
    if constexpr (kCaching && std::is_same_v<T, double>) {
      // The last solve for the same state, inputs and parameters (the lift-off guards of a model
      // read the contact forces of the state its flow was just evaluated at).
      ConstrainedCache& cache = LastConstrained();
      if (cache.valid && cache.closed == closed.bits() && cache.has_u == (u != nullptr) &&
          Same(cache.q, q, kNq) && Same(cache.dq, dq, kNq) &&
          (u == nullptr || Same(cache.u, u, K::kNu)) && Same(cache.p, p, kNp)) {
        for (int i = 0; i < kNq; ++i) (*ddq)[i] = cache.ddq[i];
        for (int c = 0; c < kNc; ++c) (*lambda)[c] = Vec2<T>(cache.lambda[2 * c], cache.lambda[2 * c + 1]);
        return cache.status;
      }
      const SolveStatus status = SolveConstrainedDynamics(q, dq, p, closed, ddq, lambda, u);
      cache.valid = true;
      cache.closed = closed.bits();
      cache.has_u = u != nullptr;
      std::copy(q, q + kNq, cache.q);
      std::copy(dq, dq + kNq, cache.dq);
      if (u != nullptr) std::copy(u, u + K::kNu, cache.u);
      std::copy(p, p + kNp, cache.p);
      for (int i = 0; i < kNq; ++i) cache.ddq[i] = (*ddq)[i];
      for (int c = 0; c < kNc; ++c) {
        cache.lambda[2 * c] = (*lambda)[c][0];
        cache.lambda[2 * c + 1] = (*lambda)[c][1];
      }
      cache.status = status;
      return status;
    } else {
      return SolveConstrainedDynamics(q, dq, p, closed, ddq, lambda, u);
    }
  }

  // ConstrainedDynamics without the cache of the last solve (for checks of the cache). Defined
  // after the class, with Impact: see HYBRIDGAIT_EXTERN_MULTIBODY_IMPACT.
  template <typename T>
  SolveStatus SolveConstrainedDynamics(const T* q, const T* dq, const double* p,
                                       ContactSet closed, VectorQ<T>* ddq,
                                       ContactVectors<T>* lambda, const T* u = nullptr) const;

  // ---- Contacts ----

  // Positions and Jacobians of all contacts (first-order pass; bias is set to zero).
  template <typename T>
  void ContactJacobians(const T* q, const double* p, ContactKinematics<T>* contacts) const {
    FirstOrderTerms<T>(q, p, nullptr, contacts);
  }
  // Positions, Jacobians and dJ/dt dq of all contacts.
  template <typename T>
  void Contacts(const T* q, const T* dq, const double* p, ContactKinematics<T>* contacts) const {
    MatrixQ<T> M;
    VectorQ<T> h;
    Dynamics(q, dq, p, &M, &h, contacts);
  }
  // Position of the contact point of contact c (bottom of its disk); plain evaluation.
  template <typename T>
  Vec2<T> ContactPosition(const T* q, const double* p, int c) const {
    std::array<ContactPoint<T>, kNc> cp;
    k_.Contacts(q, p, cp.data());
    return Vec2<T>(cp[c].centre[0], cp[c].centre[1] - T(cp[c].radius));
  }
  // Height of contact c above the ground (y of its contact point). For double with generated code
  // for K (generated.h), the generated heights: the same operations as ContactPosition's plain
  // evaluation, without the x coordinates (the guards of walkers call this at every step).
  template <typename T>
  T ContactHeight(const T* q, const double* p, int c) const {
    if constexpr (kGenerated && kNc > 0 && std::is_same_v<T, double>) {
      double height[kNc > 0 ? kNc : 1];
      GeneratedHeights(q, p, height);
      return height[c];
    } else {
      return ContactPosition(q, p, c)[1];
    }
  }
  // The heights of all contacts (kNc values), as ContactHeight computes them one by one.
  template <typename T>
  void ContactHeights(const T* q, const double* p, T* height) const {
    if constexpr (kGenerated && kNc > 0 && std::is_same_v<T, double>) {
      GeneratedHeights(q, p, height);
    } else if constexpr (kNc > 0) {
      std::array<ContactPoint<T>, kNc> cp;
      k_.Contacts(q, p, cp.data());
      for (int c = 0; c < kNc; ++c) height[c] = cp[c].centre[1] - T(cp[c].radius);
    }
  }

  // ---- Perfectly inelastic impact (seed paper eq. 1.8) ----

  // Post-impact velocities. The contacts in `closing` strike the ground and are brought to rest
  // whatever the sign of their impulse (the caller's event decided that they strike). The contacts
  // in `closed_before` (already on the ground) obey complementarity (eq. 1.8b): each either stays
  // at rest with a pushing impulse Lambda_y >= 0, or is released with zero impulse and a separating
  // normal velocity >= 0. Solved exactly by enumerating the subsets of `closed_before` that stay
  // closed, largest first; the first consistent one is returned (for J M^-1 J^T positive definite
  // the complementarity problem has exactly one solution). With closed_before empty this is the
  // plain plastic impact M (dq+ - dq-) = J^T Lambda, J dq+ = 0 of the closing contacts:
  //   Lambda = -(J M^-1 J^T)^-1 J dq-,   dq+ = dq- + M^-1 J^T Lambda.
  template <typename T>
  ImpactStatus Impact(const T* q, const T* dq_minus, const double* p, ContactSet closing,
                      ContactSet closed_before, ImpactResult<T>* out) const;

  // ---- Bodies, energy, momentum ----

  // Pose and velocity of every body.
  template <typename T>
  void Bodies(const T* q, const T* dq, const double* p, std::array<BodyMotion<T>, kNb>* out) const {
    using D = ceres::Jet<T, 1>;
    std::array<D, kNq> qd;
    for (int i = 0; i < kNq; ++i) {
      qd[i].a = q[i];
      qd[i].v[0] = dq[i];
    }
    std::array<Pose<D>, kNb> poses;
    k_.Bodies(qd.data(), p, poses.data());
    for (int b = 0; b < kNb; ++b) {
      for (int c = 0; c < 2; ++c) {
        (*out)[b].position[c] = poses[b].position[c].a;
        (*out)[b].velocity[c] = poses[b].position[c].v[0];
      }
      (*out)[b].angle = poses[b].angle.a;
      (*out)[b].angular_velocity = poses[b].angle.v[0];
    }
  }
  // T = dq^T M dq / 2.
  template <typename T>
  T KineticEnergy(const T* q, const T* dq, const double* p) const {
    const MatrixQ<T> M = MassMatrix(q, p);
    const Eigen::Map<const VectorQ<T>> v(dq);
    return T(0.5) * v.dot(M * v);
  }
  // Gravitational potential V = -sum_b m_b g . position_b (generalized forces such as springs are
  // not included).
  template <typename T>
  T PotentialEnergy(const T* q, const double* p) const {
    std::array<Pose<T>, kNb> poses;
    k_.Bodies(q, p, poses.data());
    std::array<BodyInertia, kNb> inertia;
    k_.Inertias(p, inertia.data());
    const Eigen::Vector2d g = k_.Gravity(p);
    T v = T(0.0);
    for (int b = 0; b < kNb; ++b) {
      v -= inertia[b].mass * (g[0] * poses[b].position[0] + g[1] * poses[b].position[1]);
    }
    return v;
  }
  // Angular momentum (counter-clockwise positive) of the whole mechanism about a fixed point.
  template <typename T>
  T AngularMomentum(const T* q, const T* dq, const double* p, const Vec2<T>& point) const {
    std::array<BodyMotion<T>, kNb> bodies;
    Bodies(q, dq, p, &bodies);
    std::array<BodyInertia, kNb> inertia;
    k_.Inertias(p, inertia.data());
    T L = T(0.0);
    for (int b = 0; b < kNb; ++b) {
      const Vec2<T> r = bodies[b].position - point;
      const Vec2<T>& v = bodies[b].velocity;
      L += inertia[b].mass * (r[0] * v[1] - r[1] * v[0]) +
           inertia[b].inertia * bodies[b].angular_velocity;
    }
    return L;
  }

 private:
  static bool ValidSet(ContactSet s) { return kNc >= 32 || (s.bits() >> kNc) == 0; }
  // What every constrained solve starts from, the block and the dense one alike: ddq and lambda
  // NaN (as a failed solve leaves them), then M, h and the contact kinematics at (q, dq). False
  // (and nothing evaluated) for a contact set naming contacts the mechanism lacks.
  template <typename T>
  bool ConstrainedTerms(const T* q, const T* dq, const double* p, ContactSet closed, const T* u,
                        VectorQ<T>* ddq, ContactVectors<T>* lambda, MatrixQ<T>* M,
                        VectorQ<T>* h, ContactKinematics<T>* ck) const {
    ddq->setConstant(T(std::nan("")));
    for (int c = 0; c < kNc; ++c) (*lambda)[c].setConstant(T(std::nan("")));
    if (!ValidSet(closed)) return false;
    Dynamics<T>(q, dq, p, M, h, ck, nullptr, u);
    return true;
  }

  // ---- Caches ----
  // With K::kNumParameters declared (and K without data members, so that results depend on the
  // arguments alone), gravity and inertias are computed once per parameter vector, and the last
  // double-precision ConstrainedDynamics solve is reused for identical arguments. Keys are compared
  // bit for bit, so a hit returns exactly what a fresh computation would. The caches are
  // thread_local: concurrent use of one model from several threads stays safe.
  static constexpr int kNp = K::kNumParameters;
  static constexpr bool kCaching = kNp > 0 && std::is_empty_v<K>;
  static constexpr int kNpKey = kNp > 0 ? kNp : 1;

  struct ParameterTerms {
    double mass[kNb], inertia[kNb], gravity[2];
  };
  struct ParameterCache {
    bool valid;
    double p[kNpKey];
    ParameterTerms terms;
  };
  struct ConstrainedCache {
    bool valid;
    bool has_u;
    std::uint32_t closed;
    double q[kNq], dq[kNq], u[K::kNu > 0 ? K::kNu : 1], p[kNpKey];
    double ddq[kNq], lambda[2 * (kNc > 0 ? kNc : 1)];
    SolveStatus status;
  };
  static ParameterCache& LastParameters() {
    static thread_local ParameterCache cache{};
    return cache;
  }
  static ConstrainedCache& LastConstrained() {
    static thread_local ConstrainedCache cache{};
    return cache;
  }
  static bool Same(const double* a, const double* b, int n) {
    return std::memcmp(a, b, sizeof(double) * static_cast<size_t>(n)) == 0;
  }
  // Same for a size known at compile time: every word compared, without early exits, so that the
  // comparison compiles to a few vector instructions (the flows check the parameter key on every
  // call).
  template <int N>
  static bool SameBits(const double* a, const double* b) {
    std::uint64_t diff = 0;
    for (int i = 0; i < N; ++i) {
      std::uint64_t x, y;
      std::memcpy(&x, a + i, sizeof x);
      std::memcpy(&y, b + i, sizeof y);
      diff |= x ^ y;
    }
    return diff == 0;
  }

  void ComputeParameterTerms(const double* p, ParameterTerms* out) const {
    std::array<BodyInertia, kNb> inertia;
    k_.Inertias(p, inertia.data());
    for (int b = 0; b < kNb; ++b) {
      out->mass[b] = inertia[b].mass;
      out->inertia[b] = inertia[b].inertia;
    }
    const Eigen::Vector2d g = k_.Gravity(p);
    out->gravity[0] = g[0];
    out->gravity[1] = g[1];
  }
  // The terms for p: the cache's (no copy), or computed into *scratch when not caching.
  const ParameterTerms& GetParameterTerms(const double* p, ParameterTerms* scratch) const {
    if constexpr (kCaching) {
      ParameterCache& cache = LastParameters();
      if (!cache.valid || !SameBits<kNp>(cache.p, p)) {
        ComputeParameterTerms(p, &cache.terms);
        std::copy(p, p + kNp, cache.p);
        cache.valid = true;
      }
      return cache.terms;
    } else {
      ComputeParameterTerms(p, scratch);
      return *scratch;
    }
  }

  // The inputs of the generalized forces: u, or zeros where u is nullptr.
  template <typename T>
  static std::array<T, (K::kNu > 0 ? K::kNu : 1)> Inputs(const T* u) {
    std::array<T, (K::kNu > 0 ? K::kNu : 1)> in;
    for (int i = 0; i < static_cast<int>(in.size()); ++i) in[i] = u && i < K::kNu ? u[i] : T(0.0);
    return in;
  }

  // The generated contact heights (generated.h).
  static void GeneratedHeights(const double* q, const double* p, double* height) {
    GeneratedDynamics<K>::ContactHeights(q, p, height);
  }

  // The hot path of the flows (T = double). With generated code for K (generated.h): that code,
  // then the generalized forces (in the model's translation unit of its flow, where the generated
  // code is compiled in, ModelImpl's flattened FlowMap inlines it). Otherwise Dynamics'
  // kinematics, M and h compiled as one function, the mechanism's kinematics and the Taylor2
  // arithmetic inlined into it (calls to the author's templates and the returned Taylor2 values
  // otherwise go through memory).
  void DynamicsDouble(const double* q, const double* dq, const double* p, MatrixQ<double>* M,
                      VectorQ<double>* h, ContactKinematics<double>* contacts,
                      const double* u) const {
    if constexpr (kGenerated) {
      ParameterTerms scratch;
      const ParameterTerms& pt = GetParameterTerms(p, &scratch);
      if constexpr (kNc > 0) {
        if (contacts) {
          static_assert(sizeof(ContactVectors<double>) == sizeof(double) * 2 * kNc &&
                            sizeof(contacts->jacobian) == sizeof(double) * 2 * kNq * kNc,
                        "contact kinematics are contiguous doubles");
          GeneratedDynamics<K>::EvaluateWithContacts(
              q, dq, p, pt.mass, pt.inertia, pt.gravity, M->data(), h->data(),
              contacts->position[0].data(), contacts->jacobian[0].data(), contacts->bias[0].data());
        } else {
          GeneratedDynamics<K>::Evaluate(q, dq, p, pt.mass, pt.inertia, pt.gravity, M->data(),
                                         h->data());
        }
      } else {
        GeneratedDynamics<K>::Evaluate(q, dq, p, pt.mass, pt.inertia, pt.gravity, M->data(),
                                       h->data());
      }
      AddGeneralizedForces(q, dq, p, u, h);
    } else {
      SecondOrderTermsFlat(q, dq, p, M, h, contacts, u);
    }
  }
  // The Jet path with generated code (T = ceres::Jet<double, N>, the exact Jacobians of the flows):
  // the values of M, h (and the contact kinematics) and their partial derivatives with respect to
  // q and dq from the generated code, combined with the derivative parts of q and dq by the chain
  // rule; then the generalized forces on the Jets.
  template <int N>
  void DynamicsJet(const ceres::Jet<double, N>* q, const ceres::Jet<double, N>* dq,
                   const double* p, MatrixQ<ceres::Jet<double, N>>* M,
                   VectorQ<ceres::Jet<double, N>>* h,
                   ContactKinematics<ceres::Jet<double, N>>* contacts,
                   const ceres::Jet<double, N>* u) const {
    using J = ceres::Jet<double, N>;
    constexpr int kNc1 = kNc > 0 ? kNc : 1;
    double qa[kNq], dqa[kNq];
    Eigen::Matrix<double, 2 * kNq, N> V;  // rows: the derivative parts of q, then of dq
    for (int i = 0; i < kNq; ++i) {
      qa[i] = q[i].a;
      dqa[i] = dq[i].a;
      V.row(i) = q[i].v.transpose();
      V.row(kNq + i) = dq[i].v.transpose();
    }
    ParameterTerms scratch;
    const ParameterTerms& pt = GetParameterTerms(p, &scratch);
    double Mv[kNq * kNq], hv[kNq];
    Eigen::Matrix<double, kNq * kNq, kNq> dM;
    Eigen::Matrix<double, kNq, 2 * kNq> dh;
    const auto set = [](double a, const auto& v, J* x) {
      x->a = a;
      x->v = v.transpose();
    };
    bool done = false;  // with the contact kinematics
    if constexpr (kNc > 0) {
      if (contacts) {
        double pos[2 * kNc1], jac[2 * kNq * kNc1], bias[2 * kNc1];
        Eigen::Matrix<double, 2 * kNc1, kNq> dpos;
        Eigen::Matrix<double, 2 * kNq * kNc1, kNq> djac;
        Eigen::Matrix<double, 2 * kNc1, 2 * kNq> dbias;
        GeneratedDynamics<K>::EvaluateWithContactsDerivatives(
            qa, dqa, p, pt.mass, pt.inertia, pt.gravity, Mv, hv, pos, jac, bias, dM.data(),
            dh.data(), dpos.data(), djac.data(), dbias.data());
        const Eigen::Matrix<double, 2 * kNc1, N> posv = dpos * V.template topRows<kNq>();
        const Eigen::Matrix<double, 2 * kNq * kNc1, N> jacv = djac * V.template topRows<kNq>();
        const Eigen::Matrix<double, 2 * kNc1, N> biasv = dbias * V;
        for (int c = 0; c < kNc; ++c) {
          for (int i = 0; i < 2; ++i) {
            set(pos[2 * c + i], posv.row(2 * c + i), &contacts->position[c][i]);
            set(bias[2 * c + i], biasv.row(2 * c + i), &contacts->bias[c][i]);
            for (int j = 0; j < kNq; ++j) {
              const int k = 2 * kNq * c + i + 2 * j;
              set(jac[k], jacv.row(k), &contacts->jacobian[c](i, j));
            }
          }
        }
        done = true;
      }
    }
    if (!done) {
      GeneratedDynamics<K>::EvaluateDerivatives(qa, dqa, p, pt.mass, pt.inertia, pt.gravity, Mv,
                                                hv, dM.data(), dh.data());
    }
    const Eigen::Matrix<double, kNq * kNq, N> Mvj = dM * V.template topRows<kNq>();
    const Eigen::Matrix<double, kNq, N> hvj = dh * V;
    for (int c = 0; c < kNq; ++c) {
      for (int r = 0; r < kNq; ++r) set(Mv[r + kNq * c], Mvj.row(r + kNq * c), &(*M)(r, c));
    }
    for (int r = 0; r < kNq; ++r) set(hv[r], hvj.row(r), &(*h)[r]);
    AddGeneralizedForces(q, dq, p, u, h);
  }

#if defined(__GNUC__)
  __attribute__((flatten))
#endif
  void SecondOrderTermsFlat(const double* q, const double* dq, const double* p,
                            MatrixQ<double>* M, VectorQ<double>* h,
                            ContactKinematics<double>* contacts, const double* u) const {
    SecondOrderTerms<double>(q, dq, p, M, h, contacts, u);
  }
  template <typename T>
  void AddGeneralizedForces(const T* q, const T* dq, const double* p, const T* u,
                            VectorQ<T>* h) const {
    std::array<T, kNq> tau;
    for (int i = 0; i < kNq; ++i) tau[i] = T(0.0);
    k_.GeneralizedForces(q, dq, Inputs(u).data(), p, tau.data());
    for (int i = 0; i < kNq; ++i) (*h)[i] += tau[i];
  }

  // M, h and (if contacts is not null) the contact kinematics from one Taylor2 pass.
  template <typename T>
  void SecondOrderTerms(const T* q, const T* dq, const double* p, MatrixQ<T>* M, VectorQ<T>* h,
                        ContactKinematics<T>* contacts, const T* u) const {
    std::array<SecondOrder<T>, kNq> qs;
    for (int i = 0; i < kNq; ++i) qs[i] = SecondOrder<T>::Coordinate(q[i], dq[i], i);
    std::array<Pose<SecondOrder<T>>, kNb> poses;
    std::array<ContactPoint<SecondOrder<T>>, (kNc > 0 ? kNc : 1)> cp;
    constexpr bool kJoint = HasKinematics<K, SecondOrder<T>>::value;
    if constexpr (kJoint && kNc > 0) {
      k_.Kinematics(qs.data(), p, poses.data(), contacts != nullptr ? cp.data() : nullptr);
    } else {
      k_.Bodies(qs.data(), p, poses.data());
    }
    ParameterTerms scratch;
    const ParameterTerms& pt = GetParameterTerms(p, &scratch);
    AssembleMassAndBias<T, double>(poses.data(), pt.mass, pt.inertia, pt.gravity, M, h);
    AddGeneralizedForces(q, dq, p, u, h);
    if constexpr (kNc > 0) {
      if (contacts) {
        if constexpr (!kJoint) k_.Contacts(qs.data(), p, cp.data());
        double radius[kNc];
        for (int c = 0; c < kNc; ++c) radius[c] = cp[c].radius;
        AssembleContacts<T, double>(cp.data(), radius, contacts);
      }
    }
  }

  // C = sum_b m_b J_b^T dJ_b/dt + j_b r_b^T dr_b/dt, from one pass with the nested Jet
  // Jet<Jet<T, 1>, NQ> seeded with q (outer) and dq (inner): the outer derivative's inner part is
  // (d^2 s/dq^2) dq, the rows of dJ/dt.
  template <typename T>
  MatrixQ<T> Coriolis(const T* q, const T* dq, const double* p) const {
    std::array<NestedSecondOrder<T>, kNq> qs;
    for (int i = 0; i < kNq; ++i) {
      qs[i].a.a = q[i];
      qs[i].a.v[0] = dq[i];
      qs[i].v[i].a = T(1.0);
    }
    std::array<Pose<NestedSecondOrder<T>>, kNb> poses;
    k_.Bodies(qs.data(), p, poses.data());
    std::array<BodyInertia, kNb> inertia;
    k_.Inertias(p, inertia.data());
    MatrixQ<T> C = MatrixQ<T>::Zero();
    for (int b = 0; b < kNb; ++b) {
      Eigen::Matrix<T, 2, kNq> Jb, dJb;
      Eigen::Matrix<T, 1, kNq> rb, drb;
      for (int k = 0; k < kNq; ++k) {
        for (int c = 0; c < 2; ++c) {
          Jb(c, k) = poses[b].position[c].v[k].a;
          dJb(c, k) = poses[b].position[c].v[k].v[0];
        }
        rb(0, k) = poses[b].angle.v[k].a;
        drb(0, k) = poses[b].angle.v[k].v[0];
      }
      C.noalias() += inertia[b].mass * (Jb.transpose() * dJb);
      if (inertia[b].inertia != 0) C.noalias() += inertia[b].inertia * (rb.transpose() * drb);
    }
    return C;
  }

  // M and contact positions/Jacobians from a first-order pass (either may be nullptr).
  template <typename T>
  void FirstOrderTerms(const T* q, const double* p, MatrixQ<T>* M,
                       ContactKinematics<T>* contacts) const {
    std::array<FirstOrder<T>, kNq> qs;
    for (int i = 0; i < kNq; ++i) qs[i] = FirstOrder<T>(q[i], i);
    if (M) {
      std::array<Pose<FirstOrder<T>>, kNb> poses;
      k_.Bodies(qs.data(), p, poses.data());
      std::array<BodyInertia, kNb> inertia;
      k_.Inertias(p, inertia.data());
      M->setZero();
      for (int b = 0; b < kNb; ++b) {
        Eigen::Matrix<T, 2, kNq> Jb;
        Eigen::Matrix<T, 1, kNq> rb;
        for (int k = 0; k < kNq; ++k) {
          Jb(0, k) = poses[b].position[0].v[k];
          Jb(1, k) = poses[b].position[1].v[k];
          rb(0, k) = poses[b].angle.v[k];
        }
        M->noalias() += inertia[b].mass * (Jb.transpose() * Jb);
        if (inertia[b].inertia != 0) M->noalias() += inertia[b].inertia * (rb.transpose() * rb);
      }
    }
    if constexpr (kNc > 0) {
      if (contacts) {
        std::array<ContactPoint<FirstOrder<T>>, kNc> cp;
        k_.Contacts(qs.data(), p, cp.data());
        for (int c = 0; c < kNc; ++c) {
          const double r = cp[c].radius;
          for (int k = 0; k < kNq; ++k) {
            contacts->jacobian[c](0, k) = cp[c].centre[0].v[k] + r * cp[c].angle.v[k];
            contacts->jacobian[c](1, k) = cp[c].centre[1].v[k];
          }
          contacts->position[c] = Vec2<T>(cp[c].centre[0].a, cp[c].centre[1].a - T(r));
          contacts->bias[c] = Vec2<T>(T(0.0), T(0.0));
        }
      }
    }
  }

  // Solves  x = u + M^-1 A^T lambda,  A x + c = 0  for the contacts in `set` (A: their stacked
  // Jacobians, c: their stacked `bias` or zero). Writes x and lambda (zero outside `set`).
  // Redundant constraints (a flat bar with both ends down) make S = A M^-1 A^T only positive
  // semidefinite: the pivoted LDLT then picks one of the equivalent lambda, and x is still unique.
  // Returns false if the constraints cannot be met (residual check) or S is not semidefinite.
  template <typename T>
  static bool SolveConstrained(const Eigen::LLT<MatrixQ<T>>& llt, const ContactKinematics<T>& ck,
                               ContactSet set, const VectorQ<T>& u, const ContactVectors<T>* bias,
                               VectorQ<T>* x, ContactVectors<T>* lambda) {
    for (int c = 0; c < kNc; ++c) (*lambda)[c] = Vec2<T>(T(0.0), T(0.0));
    const int k = 2 * set.size();
    if (k == 0) {
      *x = u;
      return true;
    }
    // Fixed-size matrices for one and two closed contacts (Eigen unrolls them), else sizes
    // bounded by the number of contacts. The callers pass only sets of the mechanism's own
    // contacts (ValidSet), so with at most two contacts the variable-size solve is unreachable and
    // not instantiated (its LDLT is a large part of a mechanism's compile time).
    if (k == 2) return SolveConstrainedSized<T, 2>(llt, ck, set, u, bias, x, lambda);
    if constexpr (kNc >= 2) {
      if (k == 4) return SolveConstrainedSized<T, 4>(llt, ck, set, u, bias, x, lambda);
    }
    if constexpr (kNc > 2) {
      return SolveConstrainedSized<T, Eigen::Dynamic>(llt, ck, set, u, bias, x, lambda);
    } else {
      return false;
    }
  }

  template <typename T, int R>
  static bool SolveConstrainedSized(const Eigen::LLT<MatrixQ<T>>& llt,
                                    const ContactKinematics<T>& ck, ContactSet set,
                                    const VectorQ<T>& u, const ContactVectors<T>* bias,
                                    VectorQ<T>* x, ContactVectors<T>* lambda) {
    const int k = 2 * set.size();
    constexpr int kMax = R == Eigen::Dynamic ? 2 * (kNc > 0 ? kNc : 1) : R;
    Eigen::Matrix<T, R, kNq, 0, kMax, kNq> A;
    A.resize(k, kNq);
    Eigen::Matrix<T, R, 1, 0, kMax, 1> rhs;
    rhs.resize(k);
    int row = 0;
    for (int c = 0; c < kNc; ++c) {
      if (!set.contains(c)) continue;
      A.template middleRows<2>(row) = ck.jacobian[c];
      rhs.template segment<2>(row) = -(ck.jacobian[c] * u);
      if (bias) rhs.template segment<2>(row) -= (*bias)[c];
      row += 2;
    }
    // M^-1 A^T column by column: Eigen's solve with a matrix right-hand side takes its blocked
    // (BLAS-3) path even for these few columns.
    Eigen::Matrix<T, kNq, R, 0, kNq, kMax> MinvAt(kNq, k);
    for (int j = 0; j < k; ++j) MinvAt.col(j) = llt.solve(VectorQ<T>(A.row(j).transpose()));
    const Eigen::Matrix<T, R, R, 0, kMax, kMax> S = A * MinvAt;
    Eigen::LDLT<Eigen::Matrix<T, R, R, 0, kMax, kMax>> ldlt(S);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
    const Eigen::Matrix<T, R, 1, 0, kMax, 1> lam = ldlt.solve(rhs);
    *x = u + MinvAt * lam;
    // Constraint residual A x + c (= S lam - rhs), against the backward error of the solve
    // (|rhs| + |S| |lam|): large only if the constraints are inconsistent, not merely
    // ill-conditioned (two contacts close together).
    double scale = 0, residual = 0, s_norm = 0, lam_norm = 0;
    const Eigen::Matrix<T, R, 1, 0, kMax, 1> res = S * lam - rhs;
    for (int i = 0; i < k; ++i) {
      scale = std::fmax(scale, std::fabs(ScalarValue(rhs[i])));
      residual = std::fmax(residual, std::fabs(ScalarValue(res[i])));
      lam_norm = std::fmax(lam_norm, std::fabs(ScalarValue(lam[i])));
      for (int j = 0; j < k; ++j) s_norm = std::fmax(s_norm, std::fabs(ScalarValue(S(i, j))));
    }
    if (!(residual <= 1e-9 * (scale + s_norm * lam_norm) + 1e-13)) return false;
    row = 0;
    for (int c = 0; c < kNc; ++c) {
      if (!set.contains(c)) continue;
      (*lambda)[c] = lam.template segment<2>(row);
      row += 2;
    }
    return true;
  }

  // Complementarity (eq. 1.8b) for the optional contacts: those kept must push, those released
  // must separate.
  template <typename T>
  static bool Consistent(const ContactKinematics<T>& ck, ContactSet optional, ContactSet set,
                         const ImpactResult<T>* r, double vscale) {
    double lscale = 0;
    for (int c = 0; c < kNc; ++c) {
      lscale = std::fmax(lscale, std::fmax(std::fabs(ScalarValue(r->impulse[c][0])),
                                           std::fabs(ScalarValue(r->impulse[c][1]))));
    }
    for (int c = 0; c < kNc; ++c) {
      if (!optional.contains(c)) continue;
      if (set.contains(c)) {
        if (ScalarValue(r->impulse[c][1]) < -kComplementarityTolerance * lscale) return false;
      } else {
        const T vy = ck.jacobian[c].row(1).dot(r->dq_plus);
        if (ScalarValue(vy) < -kComplementarityTolerance * vscale) return false;
      }
    }
    return true;
  }

  // M ddq = h + J^T lambda, J ddq + dJ/dt dq = 0 for the contacts in `closed`, through the
  // Cholesky factorization of M (ddq and lambda as for ConstrainedDynamics; ddq untouched on
  // failure).
  template <typename T>
  static SolveStatus DenseSolve(const MatrixQ<T>& M, const VectorQ<T>& h,
                                const ContactKinematics<T>& ck, ContactSet closed,
                                VectorQ<T>* ddq, ContactVectors<T>* lambda) {
    Eigen::LLT<MatrixQ<T>> llt(M);
    if (llt.info() != Eigen::Success) return SolveStatus::kSingular;
    const VectorQ<T> free_ddq = llt.solve(h);
    return SolveConstrained(llt, ck, closed, free_ddq, &ck.bias, ddq, lambda)
               ? SolveStatus::kOk
               : SolveStatus::kSingular;
  }

  // The same through K's diagonal mass block (block_solve.h): the contact system of one or two
  // closed contacts by Cholesky; more contacts, or a contact system that is only semidefinite
  // (redundant constraints), go to DenseSolve.
  static SolveStatus BlockSolve(const MatrixQ<double>& M, const VectorQ<double>& h,
                                const ContactKinematics<double>& ck, ContactSet closed,
                                VectorQ<double>* ddq, ContactVectors<double>* lambda) {
    constexpr int kNd = static_cast<int>(K::kDiagonalMassBlock.size());
    DiagonalBlockSolver<kNq, kNd> solver(K::kDiagonalMassBlock);
    if (!solver.Factor(M.data())) return SolveStatus::kSingular;
    VectorQ<double> free_ddq;
    solver.Solve(h.data(), free_ddq.data());
    const int k = 2 * closed.size();
    bool solved = false;
    if (k == 0) {
      for (int c = 0; c < kNc; ++c) (*lambda)[c] = Vec2<double>(0.0, 0.0);
      *ddq = free_ddq;
      return SolveStatus::kOk;
    } else if (k == 2) {
      solved = BlockContactSolve<2>(solver, ck, closed, free_ddq, ddq, lambda);
    } else if constexpr (kNc >= 2) {
      if (k == 4) solved = BlockContactSolve<4>(solver, ck, closed, free_ddq, ddq, lambda);
    }
    return solved ? SolveStatus::kOk : DenseSolve(M, h, ck, closed, ddq, lambda);
  }
  template <int R, class Solver>
  static bool BlockContactSolve(const Solver& solver,
                                const ContactKinematics<double>& ck, ContactSet closed,
                                const VectorQ<double>& free_ddq, VectorQ<double>* ddq,
                                ContactVectors<double>* lambda) {
    // Constraint rows J_i, Y = M^-1 J^T (row i: M^-1 J_i^T), G = J Y, rhs = -(J free + bias).
    double J[R][kNq], Y[R][kNq], G[R][R], rhs[R], lam[R];
    int row = 0;
    for (int c = 0; c < kNc; ++c) {
      if (!closed.contains(c)) continue;
      for (int r = 0; r < 2; ++r, ++row) {
        double jf = 0;
        for (int i = 0; i < kNq; ++i) {
          J[row][i] = ck.jacobian[c](r, i);
          jf += J[row][i] * free_ddq[i];
        }
        rhs[row] = -jf - ck.bias[c][r];
      }
    }
    for (int i = 0; i < R; ++i) solver.Solve(J[i], Y[i]);
    for (int i = 0; i < R; ++i) {
      for (int j = 0; j <= i; ++j) {
        double g = 0;
        for (int m = 0; m < kNq; ++m) g += J[i][m] * Y[j][m];
        G[i][j] = G[j][i] = g;
      }
    }
    if (!SolveSpd<R>(G, rhs, lam)) return false;
    // The residual check of SolveConstrainedSized: G lam - rhs against the solve's backward error.
    // (Maxima as fmax takes them, a NaN operand ignored, without fmax's library call.)
    const auto max = [](double a, double b) { return b > a ? b : a; };
    double scale = 0, residual = 0, g_norm = 0, lam_norm = 0;
    for (int i = 0; i < R; ++i) {
      double res = -rhs[i];
      for (int j = 0; j < R; ++j) {
        res += G[i][j] * lam[j];
        g_norm = max(g_norm, std::fabs(G[i][j]));
      }
      scale = max(scale, std::fabs(rhs[i]));
      residual = max(residual, std::fabs(res));
      lam_norm = max(lam_norm, std::fabs(lam[i]));
    }
    if (!(residual <= 1e-9 * (scale + g_norm * lam_norm) + 1e-13)) return false;
    for (int i = 0; i < kNq; ++i) {
      double x = free_ddq[i];
      for (int j = 0; j < R; ++j) x += Y[j][i] * lam[j];
      (*ddq)[i] = x;
    }
    row = 0;
    for (int c = 0; c < kNc; ++c) {
      if (closed.contains(c)) {
        (*lambda)[c] = Vec2<double>(lam[row], lam[row + 1]);
        row += 2;
      } else {
        (*lambda)[c] = Vec2<double>(0.0, 0.0);
      }
    }
    return true;
  }

  K k_;
};

// The two constrained solves, defined outside the class so that they are not inline: a file that
// includes a model's header and sees the model's HYBRIDGAIT_EXTERN_MULTIBODY_* declarations
// does not compile them again (they are the bulk of a multibody model's compile time: LLT, the
// fixed- and variable-size constrained solves and the complementarity enumeration).
template <typename K>
template <typename T>
SolveStatus Multibody<K>::SolveConstrainedDynamics(const T* q, const T* dq, const double* p,
                                                   ContactSet closed, VectorQ<T>* ddq,
                                                   ContactVectors<T>* lambda, const T* u) const {
  MatrixQ<T> M;
  VectorQ<T> h;
  ContactKinematics<T> ck;
  if (!ConstrainedTerms(q, dq, p, closed, u, ddq, lambda, &M, &h, &ck)) {
    return SolveStatus::kInvalidContactSet;
  }
  if constexpr (kBlockSolve && std::is_same_v<T, double>) {
    return BlockSolve(M, h, ck, closed, ddq, lambda);
  } else {
    return DenseSolve(M, h, ck, closed, ddq, lambda);
  }
}

template <typename K>
template <typename T>
ImpactStatus Multibody<K>::Impact(const T* q, const T* dq_minus, const double* p,
                                  ContactSet closing, ContactSet closed_before,
                                  ImpactResult<T>* out) const {
  out->status = ImpactStatus::kOk;
  out->dq_plus.setConstant(T(std::nan("")));  // stays NaN on failure
  for (int c = 0; c < kNc; ++c) out->impulse[c] = Vec2<T>(T(0.0), T(0.0));
  out->closed_after = ContactSet();
  if (!ValidSet(closing) || !ValidSet(closed_before)) {
    return out->status = ImpactStatus::kInvalidContactSet;
  }
  MatrixQ<T> M;
  ContactKinematics<T> ck;
  FirstOrderTerms(q, p, &M, &ck);
  Eigen::LLT<MatrixQ<T>> llt(M);
  if (llt.info() != Eigen::Success) return out->status = ImpactStatus::kSingular;
  const Eigen::Map<const VectorQ<T>> dqm(dq_minus);
  const VectorQ<T> u = dqm;

  double vscale = 0;
  for (int c = 0; c < kNc; ++c) {
    const Vec2<T> v = ck.jacobian[c] * u;
    vscale = std::fmax(vscale, std::fmax(std::fabs(ScalarValue(v[0])), std::fabs(ScalarValue(v[1]))));
  }
  const ContactSet optional = closed_before.Without(closing);
  const std::uint32_t obits = optional.bits();
  const int n_optional = optional.size();
  bool any_solved = false;
  for (int keep = n_optional; keep >= 0; --keep) {
    // Every subset of `optional` with `keep` elements (subsets of obits enumerated downwards).
    for (std::uint32_t sub = obits;; sub = (sub - 1) & obits) {
      if (__builtin_popcount(sub) == keep) {
        const ContactSet set = closing | ContactSet::FromBits(sub);
        if (SolveConstrained<T>(llt, ck, set, u, nullptr, &out->dq_plus, &out->impulse)) {
          any_solved = true;
          if (Consistent(ck, optional, set, out, vscale)) {
            out->closed_after = set;
            return out->status = ImpactStatus::kOk;
          }
        }
      }
      if (sub == 0) break;
    }
  }
  return out->status = any_solved ? ImpactStatus::kNoConsistentSet : ImpactStatus::kSingular;
}

}  // namespace hybridgait::multibody

// Explicit instantiation of Multibody<K>'s constrained solves for the scalar type given after K
// (double, ceres::Jet<double, N>, ...), Impact and SolveConstrainedDynamics separately:
//   HYBRIDGAIT_EXTERN_MULTIBODY_IMPACT(K, T) / ..._CONSTRAINED_DYNAMICS(K, T) in a model's header,
//     after its class: files that include the header call the solve compiled in the model's own
//     translation units instead of compiling it again;
//   HYBRIDGAIT_INSTANTIATE_MULTIBODY_IMPACT(K, T) / ..._CONSTRAINED_DYNAMICS(K, T) in one source
//     file of the model, at namespace scope, for every (K, T) declared extern.
// At global scope or in namespace hybridgait (or one of its own). A model without them compiles the
// solves wherever it uses them, as any template.
#define HYBRIDGAIT_MULTIBODY_IMPACT_(PREFIX, K, ...)                                              \
  PREFIX template ::hybridgait::multibody::ImpactStatus                                           \
  hybridgait::multibody::Multibody<K>::Impact<__VA_ARGS__>(                                     \
      const __VA_ARGS__*, const __VA_ARGS__*, const double*, ::hybridgait::multibody::ContactSet, \
      ::hybridgait::multibody::ContactSet,                                                        \
      ::hybridgait::multibody::Multibody<K>::ImpactResult<__VA_ARGS__>*) const
#define HYBRIDGAIT_MULTIBODY_CONSTRAINED_DYNAMICS_(PREFIX, K, ...)                                \
  PREFIX template ::hybridgait::multibody::SolveStatus                                            \
  hybridgait::multibody::Multibody<K>::SolveConstrainedDynamics<__VA_ARGS__>(                   \
      const __VA_ARGS__*, const __VA_ARGS__*, const double*, ::hybridgait::multibody::ContactSet, \
      ::hybridgait::multibody::Multibody<K>::VectorQ<__VA_ARGS__>*,                              \
      ::hybridgait::multibody::Multibody<K>::ContactVectors<__VA_ARGS__>*, const __VA_ARGS__*)   \
      const
#define HYBRIDGAIT_EXTERN_MULTIBODY_IMPACT(K, ...) \
  HYBRIDGAIT_MULTIBODY_IMPACT_(extern, K, __VA_ARGS__)
#define HYBRIDGAIT_INSTANTIATE_MULTIBODY_IMPACT(K, ...) HYBRIDGAIT_MULTIBODY_IMPACT_(, K, __VA_ARGS__)
#define HYBRIDGAIT_EXTERN_MULTIBODY_CONSTRAINED_DYNAMICS(K, ...) \
  HYBRIDGAIT_MULTIBODY_CONSTRAINED_DYNAMICS_(extern, K, __VA_ARGS__)
#define HYBRIDGAIT_INSTANTIATE_MULTIBODY_CONSTRAINED_DYNAMICS(K, ...) \
  HYBRIDGAIT_MULTIBODY_CONSTRAINED_DYNAMICS_(, K, __VA_ARGS__)
