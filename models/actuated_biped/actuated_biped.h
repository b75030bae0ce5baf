// actuated_biped: the passive dynamic biped (models/passive_biped) with a torque actuator at the
// hip, driven by a Fourier excitation, walking on level ground; per README.md beside this file.
//
// It is the passive biped plus one declaration: the hip torque T(tau) = FourierExcitation of the
// excitation clock tau, acting between the legs (+T on the swing leg, -T on the stance leg, so
// its generalized force is T on alpha and 0 on gamma). Everything else (bodies, feet, rolling
// contact, the plastic touchdown with the leg swap) is the passive biped's own code.
//
// Continuous states (6): gamma, dgamma, alpha, dalpha (as the passive biped), time (the excitation
// clock: time since the last touchdown, reset to 0 by it) and posWork (positive work of the hip
// actuator). No discrete states. Parameters: the passive biped's eight (slope default 0), then
// strideFreq, hip_offset, sinhip_1..3, coship_1..3.
//
// Events: 0 touchdown (as the passive biped; also resets the clock; ends the stride), 1 power_hip
// (the hip power T dalpha changes sign: a kink of the positive-work integrand; no jump).
#pragma once

#include <memory>
#include <optional>

#include "hybridgait/core/excitation.h"
#include "hybridgait/core/model_impl.h"
#include "passive_biped/passive_biped.h"

namespace hybridgait {

namespace actuated_biped {

enum State : int { kGamma = 0, kDGamma, kAlpha, kDAlpha, kTime, kPosWork, kNumStates };
enum Event : int { kTouchdown = 0, kPowerHip, kNumEvents };
// The excitation's parameters follow the passive biped's.
constexpr int kStrideFreq = passive_biped::kNumParams;
constexpr int kHarmonics = 3;

// The passive biped's stance mechanism with the hip torque as its one input: the torque between
// the legs does work T dalpha, so it is the generalized force on alpha.
struct StanceMechanism : passive_biped::StanceMechanism {
  static constexpr int kNu = 1;
  template <typename T>
  void GeneralizedForces(const T* /*q*/, const T* /*dq*/, const T* u, const double* /*p*/,
                         T* tau) const {
    tau[1] += u[0];
  }
};

}  // namespace actuated_biped
}  // namespace hybridgait

// The stance flow's M, h from code generated at build time (multibody/generated.h).
HYBRIDGAIT_MULTIBODY_GENERATED(hybridgait::actuated_biped::StanceMechanism);

namespace hybridgait {

struct ActuatedBipedOptions {
  // Stop at every sign change of the hip power (event power_hip), so that the positive-work
  // integrand is smooth on every integration interval (COT then converges with the tolerance).
  bool stop_at_power_kinks = true;
};

class ActuatedBiped final : public ModelImpl<ActuatedBiped, 6, 2> {
 public:
  using Stance = multibody::Multibody<actuated_biped::StanceMechanism>;

  explicit ActuatedBiped(ActuatedBipedOptions options = {});

  const FourierExcitation& excitation() const { return excitation_; }
  const Stance& stance() const { return stance_; }
  const PassiveBiped& passive() const { return passive_; }

  void CheckParameters(const double* p) const override;
  // The passive biped's T + V of the legs and hip (the actuator stores no energy).
  std::optional<double> MechanicalEnergy(const double* y, const double* z,
                                         const double* p) const override;
  void StrideOutputs(const StrideEnds& s, double* values) const override;

  // Hip torque and its clock rate at clock value tau [m_0 g l_0].
  template <typename T>
  T HipTorque(const T& tau, const double* p) const {
    T torque, rate;
    excitation_.Evaluate(tau, p, &torque, &rate);
    return torque;
  }

  template <typename T>
  void Flow(double /*t*/, const T* y, const double* /*z*/, const double* p, T* dydt) const {
    using namespace actuated_biped;
    const T q[2] = {y[kGamma], y[kAlpha]};
    const T dq[2] = {y[kDGamma], y[kDAlpha]};
    const T u[1] = {HipTorque(y[kTime], p)};
    Stance::VectorQ<T> ddq;
    stance_.Accelerations(q, dq, p, &ddq, u);  // kSingular: NaN rates, reported by the simulator
    dydt[kGamma] = dq[0];
    dydt[kDGamma] = ddq[0];
    dydt[kAlpha] = dq[1];
    dydt[kDAlpha] = ddq[1];
    dydt[kTime] = T(1.0);
    const T power = u[0] * dq[1];
    dydt[kPosWork] = ScalarValue(power) > 0 ? power : T(0.0);
  }
  template <typename T>
  void Guards(double /*t*/, const T* y, const double* /*z*/, const double* p, T* g) const {
    using namespace actuated_biped;
    const T q[2] = {y[kGamma], y[kAlpha]};
    g[kTouchdown] = -stance_.ContactHeight(q, p, 1);
    g[kPowerHip] = HipTorque(y[kTime], p) * y[kDAlpha];
  }
  bool Active(int event, double /*t*/, const double* y, const double* /*z*/,
              const double* /*p*/) const {
    return event == actuated_biped::kTouchdown ? y[actuated_biped::kAlpha] > 0
                                               : options_.stop_at_power_kinks;
  }
  template <typename T>
  bool Jump(int event, double /*t*/, const T* y_minus, const double* /*z_minus*/,
            const double* p, T* y_plus, double* /*z_plus*/) const {
    using namespace actuated_biped;
    for (int i = 0; i < kNumStates; ++i) y_plus[i] = y_minus[i];
    if (event == kPowerHip) return false;  // a kink of the integrand only: the state is continuous
    passive_biped::Touchdown<T> td;
    passive_.TouchdownImpact(y_minus, p, &td);
    for (int i = 0; i < 4; ++i) y_plus[i] = td.y_plus[i];
    y_plus[kTime] = T(0.0);  // the excitation restarts with every step
    return true;
  }

 private:
  ActuatedBipedOptions options_;
  FourierExcitation excitation_;
  PassiveBiped passive_;  // its geometry, energy, step length and touchdown map
  Stance stance_;
};

// The exact-Jacobian (Jet) path is compiled once, in actuated_biped_jacobians.cc.
extern template class ModelImpl<ActuatedBiped, 6, 2>;
// The passive biped's impact on the Jet path of this model is compiled once too, in
// actuated_biped_jacobians.cc (the double one in passive_biped.cc).
HYBRIDGAIT_EXTERN_MULTIBODY_IMPACT(passive_biped::FloatingMechanism, ceres::Jet<double, 6>);

// The model with default options, for the registry (defined in actuated_biped.cc, so that the Jet
// instantiations of the model are compiled once, there).
std::unique_ptr<HybridModel> MakeActuatedBiped();

}  // namespace hybridgait
