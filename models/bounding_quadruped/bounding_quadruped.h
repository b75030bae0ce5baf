// bounding_quadruped: Remy's planar bounding quadruped (C. D. Remy, K. Buffinton, R. Siegwart, "A
// MATLAB Framework for Gait Creation", IROS 2011, model BoundingQuadruped), per README.md beside
// this file: a main body and two legs (each standing for a leg pair) with a rotational hip joint
// and a prismatic leg joint, all four driven through series-elastic actuators whose motor
// positions follow a Fourier series of the excitation clock; disc feet rolling on level ground;
// four contact phases held in the discrete state; touchdown and lift-off of both feet; the stride
// ends after one excitation period with both legs in the air.
//
// One floating-base mechanism q = (x, y, phi, alphaF, lF, alphaB, lB) serves every contact phase:
// the closed contacts (discrete states phaseF, phaseB: 1 stance, 2 flight) are held by the
// multibody layer's constrained dynamics, their lift-off events read its contact forces, and the
// touchdown maps are its plastic impacts (with complementarity for a foot already in stance,
// unless BoundingQuadrupedOptions::remy_impacts).
//
// Continuous states (16): x, dx, y, dy, phi, dphi, alphaF, dalphaF, lF, dlF, alphaB, dalphaB, lB,
// dlB, time (the excitation clock, reset by the stride end), posWork (positive actuator work).
// Discrete states (3): phaseF, phaseB, COT. Parameters: the 18 of the model, slope (an extension,
// default 0: gravity rotated by it), and the 81 excitation parameters strideFreq, sinalphaF_1 ...
// coslB_10 (FourierExcitation).
//
// Events: 0 front_touchdown, 1 front_liftoff, 2 back_touchdown, 3 back_liftoff, 4 stride_end (the
// model's five, Remy's numbering minus one), then 5..8 power_alphaF, power_lF, power_alphaB,
// power_lB: the sign changes of each actuator's power, where the positive-work integrand has a
// kink. Their jump maps are the identity; stopping there makes the work integral, and so COT,
// converge with the integrator tolerance (BoundingQuadrupedOptions::stop_at_power_kinks).
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "hybridgait/core/excitation.h"
#include "hybridgait/core/model_impl.h"
#include "hybridgait/multibody/multibody.h"

namespace hybridgait {

namespace bounding_quadruped {

enum State : int {
  kX = 0, kDX, kY, kDY, kPhi, kDPhi, kAlphaF, kDAlphaF, kLF, kDLF, kAlphaB, kDAlphaB, kLB, kDLB,
  kTime, kPosWork, kNumStates
};
enum Discrete : int { kPhaseF = 0, kPhaseB, kCOT, kNumDiscrete };
enum Param : int {
  kG = 0, kL0, kAlphaF0, kAlphaB0, kM1, kM2, kM3, kL1, kL2, kL3, kRFoot, kJ1, kJ2, kJ3, kKAlpha,
  kBAlphaRat, kKL, kBLRat, kSlope, kStrideFreq, kNumSystemParams = kStrideFreq
};
enum Event : int {
  kFrontTouchdown = 0, kFrontLiftoff, kBackTouchdown, kBackLiftoff, kStrideEnd, kPowerAlphaF,
  kPowerLF, kPowerAlphaB, kPowerLB, kNumEvents
};
enum Contact : int { kFront = 0, kBack = 1 };
constexpr int kHarmonics = 10;
constexpr double kStance = 1, kFlight = 2;
// Lift-off threshold: a stance foot lifts off when its normal force falls below -0.1 m_0 g
// (Remy's "little offset to eliminate numerical jitter"; part of the model).
constexpr double kLiftoffForce = 0.1;
// Indices of q and dq in y.
constexpr std::array<int, 7> kQ = {kX, kY, kPhi, kAlphaF, kLF, kAlphaB, kLB};
constexpr std::array<int, 7> kDQ = {kDX, kDY, kDPhi, kDAlphaF, kDLF, kDAlphaB, kDLB};

// Damping coefficients from the damping ratios: critical damping of one leg rotating about its
// hip at rest length, and of the lower leg segment on the leg spring.
inline double HipDamping(const double* p) {
  const double j_leg = p[kJ2] + p[kM2] * p[kL2] * p[kL2] + p[kJ3] +
                       p[kM3] * (p[kL0] - p[kL3]) * (p[kL0] - p[kL3]);
  return p[kBAlphaRat] * 2 * std::sqrt(p[kKAlpha] * j_leg);
}
inline double LegDamping(const double* p) { return p[kBLRat] * 2 * std::sqrt(p[kKL] * p[kM3]); }

// Series-elastic actuator forces F = (T_alphaF, F_lF, T_alphaB, F_lB) from the joint coordinates
// q, dq (mechanism order) and the motor states u = (ualphaF, dualphaF, ulF, dulF, ualphaB,
// dualphaB, ulB, dulB).
template <typename T>
void ActuatorForces(const T* q, const T* dq, const T* u, const double* p, T* F) {
  const double ka = p[kKAlpha], kl = p[kKL], ba = HipDamping(p), bl = LegDamping(p);
  F[0] = ka * (p[kAlphaF0] + u[0] - q[3]) + ba * (u[1] - dq[3]);
  F[1] = kl * (p[kL0] + u[2] - q[4]) + bl * (u[3] - dq[4]);
  F[2] = ka * (p[kAlphaB0] + u[4] - q[5]) + ba * (u[5] - dq[5]);
  F[3] = kl * (p[kL0] + u[6] - q[6]) + bl * (u[7] - dq[6]);
}

// The floating-base mechanism: five bodies (main body, upper and lower segment of each leg) and
// two disc feet; the actuators' generalized forces act on the joint coordinates.
struct Mechanism : multibody::Mechanism<7, 5, 2> {
  static constexpr int kNu = 8;
  static constexpr int kNumParameters = kNumSystemParams;  // the excitation enters through u
  // The leg coordinates (alphaF, lF, alphaB, lB): each leg's rotation moves its segments across
  // the leg axis and its extension along it, and neither leg moves the other's bodies, so M's
  // block of them is diagonal.
  static constexpr std::array<int, 4> kDiagonalMassBlock = {3, 4, 5, 6};
  void Inertias(const double* p, multibody::BodyInertia* b) const {
    b[0] = {p[kM1], p[kJ1]};
    b[1] = b[3] = {p[kM2], p[kJ2]};
    b[2] = b[4] = {p[kM3], p[kJ3]};
  }
  Eigen::Vector2d Gravity(const double* p) const {
    return p[kG] * Eigen::Vector2d(std::sin(p[kSlope]), -std::cos(p[kSlope]));
  }
  // Hips H_F, H_B and leg axes e_F, e_B (pointing from hip to foot).
  template <typename S>
  static void Frame(const S* q, const double* p, multibody::Vec2<S>* hf, multibody::Vec2<S>* hb,
                    multibody::Vec2<S>* ef, multibody::Vec2<S>* eb) {
    S sp, cp;
    multibody::SinCos(q[2], &sp, &cp);
    const multibody::Vec2<S> c(q[0], q[1]), b(cp * p[kL1], sp * p[kL1]);
    *hf = c + b;
    *hb = c - b;
    *ef = multibody::DownAxis<S>(q[3] + q[2]);
    *eb = multibody::DownAxis<S>(q[5] + q[2]);
  }
  template <typename S>
  void Bodies(const S* q, const double* p, multibody::Pose<S>* b) const {
    Kinematics<S>(q, p, b, nullptr);
  }
  template <typename S>
  void Contacts(const S* q, const double* p, multibody::ContactPoint<S>* c) const {
    Kinematics<S>(q, p, nullptr, c);
  }
  // Bodies and contacts from one evaluation of the frame (either may be null).
  template <typename S>
  void Kinematics(const S* q, const double* p, multibody::Pose<S>* b,
                  multibody::ContactPoint<S>* c) const {
    multibody::Vec2<S> hf, hb, ef, eb;
    Frame(q, p, &hf, &hb, &ef, &eb);
    if (b != nullptr) BodiesIn(q, p, hf, hb, ef, eb, b);
    if (c != nullptr) ContactsIn(q, p, hf, hb, ef, eb, c);
  }
  template <typename S>
  static void BodiesIn(const S* q, const double* p, const multibody::Vec2<S>& hf,
                       const multibody::Vec2<S>& hb, const multibody::Vec2<S>& ef,
                       const multibody::Vec2<S>& eb, multibody::Pose<S>* b) {
    b[0].position = multibody::Vec2<S>(q[0], q[1]);
    b[0].angle = q[2];
    b[1].position = hf + p[kL2] * ef;
    b[2].position = hf + (q[4] - p[kL3]) * ef;
    b[1].angle = b[2].angle = q[3] + q[2];
    b[3].position = hb + p[kL2] * eb;
    b[4].position = hb + (q[6] - p[kL3]) * eb;
    b[3].angle = b[4].angle = q[5] + q[2];
  }
  template <typename S>
  static void ContactsIn(const S* q, const double* p, const multibody::Vec2<S>& hf,
                         const multibody::Vec2<S>& hb, const multibody::Vec2<S>& ef,
                         const multibody::Vec2<S>& eb, multibody::ContactPoint<S>* c) {
    c[kFront].centre = hf + q[4] * ef;
    c[kFront].angle = q[3] + q[2];
    c[kFront].radius = p[kRFoot];
    c[kBack].centre = hb + q[6] * eb;
    c[kBack].angle = q[5] + q[2];
    c[kBack].radius = p[kRFoot];
  }
  template <typename T>
  void GeneralizedForces(const T* q, const T* dq, const T* u, const double* p, T* tau) const {
    T F[4];
    ActuatorForces(q, dq, u, p, F);
    tau[3] += F[0];
    tau[4] += F[1];
    tau[5] += F[2];
    tau[6] += F[3];
  }
};

}  // namespace bounding_quadruped
}  // namespace hybridgait

// The mechanism's M, h and contact kinematics from code generated at build time
// (multibody/generated.h).
HYBRIDGAIT_MULTIBODY_GENERATED(hybridgait::bounding_quadruped::Mechanism);

namespace hybridgait {

struct BoundingQuadrupedOptions {
  // Touchdown of a foot while the other is in stance: false (default) applies contact
  // complementarity to the foot in stance (it is released if its impulse would pull); true keeps
  // both closed whatever the sign, as Remy's jump map does (needed to reproduce his numbers where
  // the two differ; on the default stride they agree).
  bool remy_impacts = false;
  // Stop at every sign change of an actuator's power (events power_*), so that the positive-work
  // integrand is smooth on every integration interval. false: those events never fire, and COT
  // stalls near 1e-8 as the tolerance tightens.
  bool stop_at_power_kinks = true;
};

class BoundingQuadruped final : public ModelImpl<BoundingQuadruped, 16, 9> {
 public:
  using Body = multibody::Multibody<bounding_quadruped::Mechanism>;

  explicit BoundingQuadruped(BoundingQuadrupedOptions options = {});

  const Body& body() const { return body_; }
  const FourierExcitation& excitation() const { return excitation_; }
  const BoundingQuadrupedOptions& options() const { return options_; }

  // Kinetic, gravitational and spring energy [m_0 g l_0] (the springs' elongations use the motor
  // positions at the state's clock value).
  struct Energies {
    double kinetic = 0, gravity = 0, spring = 0;
  };
  Energies EnergiesAt(const double* y, const double* p) const;
  std::optional<double> MechanicalEnergy(const double* y, const double* z,
                                         const double* p) const override;
  void StrideOutputs(const StrideEnds& s, double* values) const override;

  // Motor states u (8, ualphaF, dualphaF, ulF, dulF, ualphaB, dualphaB, ulB, dulB) at clock tau.
  template <typename T>
  void MotorStates(const T& tau, const double* p, T* u) const {
    T pos[4], vel[4];
    excitation_.Evaluate(tau, p, pos, vel);
    for (int a = 0; a < 4; ++a) {
      u[2 * a] = pos[a];
      u[2 * a + 1] = vel[a];
    }
  }
  // Contacts held closed by the discrete state.
  static multibody::ContactSet Closed(const double* z) {
    using namespace bounding_quadruped;
    multibody::ContactSet s;
    if (z[kPhaseF] == kStance) s = s | multibody::ContactSet::Of({kFront});
    if (z[kPhaseB] == kStance) s = s | multibody::ContactSet::Of({kBack});
    return s;
  }
  // Everything the flow computes at (y, z): accelerations, contact forces, actuator forces and
  // motor states, for checks and for the flow itself.
  template <typename T>
  struct FlowTerms {
    std::array<T, 7> q, dq;
    std::array<T, 8> u;
    std::array<T, 4> force;  // T_alphaF, F_lF, T_alphaB, F_lB
    Body::VectorQ<T> ddq;
    Body::ContactVectors<T> lambda;  // ground force on each foot; zero for a foot in flight
    multibody::SolveStatus status = multibody::SolveStatus::kOk;
  };
  template <typename T>
  void Terms(const T* y, const double* z, const double* p, FlowTerms<T>* f) const {
    using namespace bounding_quadruped;
    for (int i = 0; i < 7; ++i) {
      f->q[i] = y[kQ[i]];
      f->dq[i] = y[kDQ[i]];
    }
    MotorStates(y[kTime], p, f->u.data());
    ActuatorForces(f->q.data(), f->dq.data(), f->u.data(), p, f->force.data());
    f->status = body_.ConstrainedDynamics(f->q.data(), f->dq.data(), p, Closed(z), &f->ddq,
                                          &f->lambda, f->u.data());
  }
  // Positive part of each actuator's mechanical power, summed: the posWork integrand.
  template <typename T>
  static T PositivePower(const FlowTerms<T>& f) {
    T w = T(0.0);
    for (int a = 0; a < 4; ++a) {
      const T power = f.force[a] * f.u[2 * a + 1];
      if (ScalarValue(power) > 0) w += power;
    }
    return w;
  }

  template <typename T>
  void Flow(double /*t*/, const T* y, const double* z, const double* p, T* dydt) const {
    using namespace bounding_quadruped;
    FlowTerms<T> f;
    Terms(y, z, p, &f);
    for (int i = 0; i < 7; ++i) {
      dydt[kQ[i]] = f.dq[i];
      dydt[kDQ[i]] = f.ddq[i];
    }
    dydt[kTime] = T(1.0);
    dydt[kPosWork] = PositivePower(f);
  }
  template <typename T>
  void Guards(double /*t*/, const T* y, const double* z, const double* p, T* g) const {
    using namespace bounding_quadruped;
    FlowTerms<T> f;
    for (int i = 0; i < 7; ++i) {
      f.q[i] = y[kQ[i]];
      f.dq[i] = y[kDQ[i]];
    }
    T height[2];
    body_.ContactHeights(f.q.data(), p, height);
    g[kFrontTouchdown] = -height[kFront];
    g[kBackTouchdown] = -height[kBack];
    g[kFrontLiftoff] = g[kBackLiftoff] = T(-1.0);
    g[kStrideEnd] = y[kTime] - 1.0 / excitation_.Frequency(p);
    MotorStates(y[kTime], p, f.u.data());
    ActuatorForces(f.q.data(), f.dq.data(), f.u.data(), p, f.force.data());
    for (int a = 0; a < 4; ++a) g[kPowerAlphaF + a] = f.force[a] * f.u[2 * a + 1];
    // Contact forces only with a foot in stance: the one solve of the constrained dynamics that
    // both lift-off functions share.
    const multibody::ContactSet closed = Closed(z);
    if (closed.empty()) return;
    body_.ConstrainedDynamics(f.q.data(), f.dq.data(), p, closed, &f.ddq, &f.lambda, f.u.data());
    if (z[kPhaseF] == kStance) g[kFrontLiftoff] = -f.lambda[kFront][1] - kLiftoffForce;
    if (z[kPhaseB] == kStance) g[kBackLiftoff] = -f.lambda[kBack][1] - kLiftoffForce;
  }
  bool Active(int event, double /*t*/, const double* y, const double* z,
              const double* /*p*/) const {
    using namespace bounding_quadruped;
    switch (event) {
      case kFrontTouchdown:
        return z[kPhaseF] == kFlight;
      case kFrontLiftoff:
        return z[kPhaseF] == kStance;
      case kBackTouchdown:
        return z[kPhaseB] == kFlight;
      case kBackLiftoff:
        return z[kPhaseB] == kStance;
      case kStrideEnd:
        return z[kPhaseF] == kFlight && z[kPhaseB] == kFlight && y[kTime] > 0;
      default:
        return options_.stop_at_power_kinks;
    }
  }
  template <typename T>
  bool Jump(int event, double /*t*/, const T* y_minus, const double* z_minus, const double* p,
            T* y_plus, double* z_plus) const {
    using namespace bounding_quadruped;
    for (int i = 0; i < kNumStates; ++i) y_plus[i] = y_minus[i];
    for (int i = 0; i < kNumDiscrete; ++i) z_plus[i] = z_minus[i];
    switch (event) {
      case kFrontTouchdown:
        Touchdown(kFront, y_minus, z_minus, p, y_plus, z_plus);
        return false;
      case kBackTouchdown:
        Touchdown(kBack, y_minus, z_minus, p, y_plus, z_plus);
        return false;
      case kFrontLiftoff:
        z_plus[kPhaseF] = kFlight;
        return false;
      case kBackLiftoff:
        z_plus[kPhaseB] = kFlight;
        return false;
      case kStrideEnd: {
        // The clock goes back by one period, so the excitation phase is periodic; COT is the
        // positive work per distance of a stride started at x = 0 with no work done.
        y_plus[kTime] = y_minus[kTime] - 1.0 / excitation_.Frequency(p);
        const double x = ScalarValue(y_minus[kX]);
        if (x > 0) z_plus[kCOT] = ScalarValue(y_minus[kPosWork]) / x;
        return true;
      }
      default:
        return false;  // a power sign change: the state is continuous
    }
  }

  // Plastic impact of foot `c` (README.md beside this file): `c` comes to rest; the other foot,
  // if in stance, obeys complementarity (or is held closed with remy_impacts). Sets the phases; on a failed
  // impact solve the velocities are NaN (the simulator reports a non-finite state).
  template <typename T>
  void Touchdown(int c, const T* y, const double* z, const double* p, T* y_plus,
                 double* z_plus) const {
    using namespace bounding_quadruped;
    const int other = 1 - c;
    const int phase[2] = {kPhaseF, kPhaseB};
    const bool other_closed = z[phase[other]] == kStance;
    multibody::ContactSet closing = multibody::ContactSet::Of({c}), before;
    if (other_closed) {
      (options_.remy_impacts ? closing : before) = multibody::ContactSet::Of({c, other});
    }
    std::array<T, 7> q, dq;
    for (int i = 0; i < 7; ++i) {
      q[i] = y[kQ[i]];
      dq[i] = y[kDQ[i]];
    }
    Body::ImpactResult<T> impact;
    body_.Impact(q.data(), dq.data(), p, closing, before, &impact);
    for (int i = 0; i < 7; ++i) y_plus[kDQ[i]] = impact.dq_plus[i];
    z_plus[phase[c]] = kStance;
    z_plus[phase[other]] = impact.closed_after.contains(other) ? kStance : kFlight;
  }

 private:
  BoundingQuadrupedOptions options_;
  FourierExcitation excitation_;
  Body body_;
};

// The exact-Jacobian (Jet) path is compiled once, in bounding_quadruped_jacobians.cc.
extern template class ModelImpl<BoundingQuadruped, 16, 9>;
// The mechanism's impact and constrained dynamics (multibody.h) are compiled once too: for double in
// bounding_quadruped.cc, for the Jet path in bounding_quadruped_jacobians.cc.
HYBRIDGAIT_EXTERN_MULTIBODY_IMPACT(bounding_quadruped::Mechanism, double);
HYBRIDGAIT_EXTERN_MULTIBODY_CONSTRAINED_DYNAMICS(bounding_quadruped::Mechanism, double);
HYBRIDGAIT_EXTERN_MULTIBODY_IMPACT(bounding_quadruped::Mechanism, ceres::Jet<double, 16>);
HYBRIDGAIT_EXTERN_MULTIBODY_CONSTRAINED_DYNAMICS(bounding_quadruped::Mechanism, ceres::Jet<double, 16>);

// The model with default options, for the registry (defined in bounding_quadruped.cc, so that the Jet
// instantiations of the model are compiled once, there).
std::unique_ptr<HybridModel> MakeBoundingQuadruped();

}  // namespace hybridgait
