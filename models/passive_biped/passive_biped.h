// passive_biped: Remy's Passive Dynamic Biped (C. D. Remy, K. Buffinton, R. Siegwart, "A MATLAB
// Framework for Gait Creation", IROS 2011), as specified in the README.md beside this file: a point-mass hip and two rigid legs with rolling circular feet
// on a slope (gravity rotated by `slope`), built with the multibody layer.
//
// Continuous states y = (gamma, dgamma, alpha, dalpha): stance-leg angle from the vertical, its
// rate, inter-leg angle (swing relative to stance), its rate. No discrete states. Parameters p =
// (slope, l_0, m1, m2, l2x, l2y, rFoot, j2), normalized units (l_0, total mass, g).
// One event, `touchdown` (rising): value touchdown_height - h_c, armed while alpha > 0, where h_c
// is the swing-foot height. Its jump map (plastic impact of the swing foot in floating-base
// coordinates, legs swapped) ends the stride.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/drawing.h"
#include "hybridgait/core/model_impl.h"
#include "hybridgait/multibody/multibody.h"

namespace hybridgait {

namespace passive_biped {

enum State : int { kGamma = 0, kDGamma = 1, kAlpha = 2, kDAlpha = 3 };
enum Param : int { kSlope = 0, kL0, kM1, kM2, kL2x, kL2y, kRFoot, kJ2, kNumParams };

// Bodies (hip, stance leg, swing leg) and contacts (stance foot, swing foot) for a hip at H and
// leg axes e, n of the stance leg (angle gamma) and the swing leg (angle theta_sw = gamma + alpha).
template <typename S>
void Geometry(const multibody::Vec2<S>& H, const S& gamma, const S& theta_sw,
              const multibody::Vec2<S>& e_st, const multibody::Vec2<S>& n_st,
              const multibody::Vec2<S>& e_sw, const multibody::Vec2<S>& n_sw, const double* p,
              multibody::Pose<S>* bodies, multibody::ContactPoint<S>* contacts) {
  if (bodies) {
    bodies[0].position = H;
    bodies[0].angle = multibody::Lift<S>(0.0);
    bodies[1].position = H + p[kL2x] * e_st + p[kL2y] * n_st;
    bodies[1].angle = gamma;
    bodies[2].position = H + p[kL2x] * e_sw + p[kL2y] * n_sw;
    bodies[2].angle = theta_sw;
  }
  if (contacts) {
    // Foot centre at rho = l_0 - rFoot along the leg axis (parameters combine with the
    // kinematics' scalar only, not among themselves: multibody/generated.h).
    contacts[0].centre = H + (p[kL0] * e_st - p[kRFoot] * e_st);
    contacts[0].angle = gamma;
    contacts[0].radius = p[kRFoot];
    contacts[1].centre = H + (p[kL0] * e_sw - p[kRFoot] * e_sw);
    contacts[1].angle = theta_sw;
    contacts[1].radius = p[kRFoot];
  }
}

// Geometry from a hip position function: the stance mechanism's hip depends on gamma's axis.
template <typename S, typename HipFn>
void EvaluateGeometry(const S& gamma, const S& alpha, HipFn hip, const double* p,
                      multibody::Pose<S>* bodies, multibody::ContactPoint<S>* contacts) {
  const S theta_sw = gamma + alpha;
  multibody::Vec2<S> e_st, n_st, e_sw, n_sw;
  multibody::DownAxes(gamma, &e_st, &n_st);
  multibody::DownAxes(theta_sw, &e_sw, &n_sw);
  Geometry<S>(hip(e_st), gamma, theta_sw, e_st, n_st, e_sw, n_sw, p, bodies, contacts);
}

// The parameter layout (ranges included) with the given default slope; shared with the actuated
// variant (models/actuated_biped), whose parameters start with these.
std::vector<Variable> ParameterVariables(double slope_default);
// The one range that couples two parameters, rFoot <= l_0; throws InvalidArgument naming `model`.
void CheckFootRadius(const std::string& model, const double* p);

inline void Inertias(const double* p, multibody::BodyInertia* b) {
  b[0] = {p[kM1], 0.0};
  b[1] = {p[kM2], p[kJ2]};
  b[2] = {p[kM2], p[kJ2]};
}
inline Eigen::Vector2d Gravity(const double* p) {
  return Eigen::Vector2d(std::sin(p[kSlope]), -std::cos(p[kSlope]));
}

// Stance phase in minimal coordinates q = (gamma, alpha): the stance foot rolls without slipping,
// so its centre is at (-rFoot gamma, rFoot) and the hip at that centre minus rho e(gamma).
struct StanceMechanism : multibody::Mechanism<2, 3, 2> {
  static constexpr int kNumParameters = kNumParams;
  void Inertias(const double* p, multibody::BodyInertia* b) const { passive_biped::Inertias(p, b); }
  Eigen::Vector2d Gravity(const double* p) const { return passive_biped::Gravity(p); }
  // Hip position: stance-foot centre (-rFoot gamma, rFoot) minus rho e(gamma).
  template <typename S>
  static multibody::Vec2<S> Hip(const S& gamma, const multibody::Vec2<S>& e_st, const double* p) {
    const double r = p[kRFoot], l0 = p[kL0];
    return multibody::Vec2<S>(-r * gamma - (l0 * e_st[0] - r * e_st[0]),
                              r - (l0 * e_st[1] - r * e_st[1]));
  }
  template <typename S>
  void Bodies(const S* q, const double* p, multibody::Pose<S>* b) const {
    EvaluateGeometry<S>(q[0], q[1], [&](const multibody::Vec2<S>& e) { return Hip(q[0], e, p); },
                        p, b, nullptr);
  }
  template <typename S>
  void Contacts(const S* q, const double* p, multibody::ContactPoint<S>* c) const {
    EvaluateGeometry<S>(q[0], q[1], [&](const multibody::Vec2<S>& e) { return Hip(q[0], e, p); },
                        p, nullptr, c);
  }
};

}  // namespace passive_biped
}  // namespace hybridgait

// The stance flow's M, h from code generated at build time (multibody/generated.h).
HYBRIDGAIT_MULTIBODY_GENERATED(hybridgait::passive_biped::StanceMechanism);

namespace hybridgait {
namespace passive_biped {

// Floating base q_f = (x_H, y_H, gamma, alpha), for the impact (README.md beside this file).
struct FloatingMechanism : multibody::Mechanism<4, 3, 2> {
  static constexpr int kNumParameters = kNumParams;
  void Inertias(const double* p, multibody::BodyInertia* b) const { passive_biped::Inertias(p, b); }
  Eigen::Vector2d Gravity(const double* p) const { return passive_biped::Gravity(p); }
  template <typename S>
  void Bodies(const S* q, const double* p, multibody::Pose<S>* b) const {
    const multibody::Vec2<S> H(q[0], q[1]);
    EvaluateGeometry<S>(q[2], q[3], [&](const multibody::Vec2<S>&) { return H; }, p, b, nullptr);
  }
  template <typename S>
  void Contacts(const S* q, const double* p, multibody::ContactPoint<S>* c) const {
    const multibody::Vec2<S> H(q[0], q[1]);
    EvaluateGeometry<S>(q[2], q[3], [&](const multibody::Vec2<S>&) { return H; }, p, nullptr, c);
  }
};

// Intermediate values of the touchdown jump map, for checks.
template <typename T>
struct Touchdown {
  Eigen::Matrix<T, 4, 1> q_f;         // (x_H, y_H, gamma+, alpha+), x-origin of the old stride
  Eigen::Matrix<T, 4, 1> dq_f_minus;  // pre-impact velocities, new labelling
  Eigen::Matrix<T, 4, 1> dq_f_plus;
  Eigen::Matrix<T, 2, 1> lambda;      // impulse on the new stance foot
  Eigen::Matrix<T, 4, 1> y_plus;
  multibody::ImpactStatus status = multibody::ImpactStatus::kOk;
};

}  // namespace passive_biped

struct PassiveBipedOptions {
  // Touchdown fires when the swing-foot height h_c falls through this value [l_0]. 0 (default):
  // the event -h_c. -1e-12 gives -(h_c + 1e-12), the seed implementation's guard; +1e-12 Remy's 2020
  // framework's -h_c + 1e-12.
  double touchdown_height = 0;
  bool IsValid(std::string* why) const;
};

class PassiveBiped final : public ModelImpl<PassiveBiped, 4, 1> {
 public:
  using Stance = multibody::Multibody<passive_biped::StanceMechanism>;
  using Floating = multibody::Multibody<passive_biped::FloatingMechanism>;

  // Throws InvalidArgument if !options.IsValid().
  explicit PassiveBiped(PassiveBipedOptions options = {});

  void CheckParameters(const double* p) const override;
  std::optional<double> MechanicalEnergy(const double* y, const double* z,
                                         const double* p) const override;
  // Distance the hip advances in a stride of a periodic gait: the shift of the x-origin at the
  // leg swap, x_H(gamma-) - x_H(gamma- + alpha-) [l_0].
  double StrideLength(const double* y_minus, const double* z_minus, const double* p) const;
  void StrideOutputs(const StrideEnds& s, double* values) const override {
    values[1] = StrideLength(s.y_minus, s.z_minus, s.p);
  }

  const Stance& stance() const { return stance_; }
  const Floating& floating() const { return floating_; }
  const PassiveBipedOptions& options() const { return options_; }

  template <typename T>
  void Flow(double /*t*/, const T* y, const double* /*z*/, const double* p, T* dydt) const {
    using namespace passive_biped;
    stance_.StateDerivative(y, {kGamma, kAlpha}, {kDGamma, kDAlpha}, p, dydt);
  }
  template <typename T>
  void Guards(double /*t*/, const T* y, const double* /*z*/, const double* p, T* g) const {
    const T q[2] = {y[passive_biped::kGamma], y[passive_biped::kAlpha]};
    g[0] = T(options_.touchdown_height) - stance_.ContactHeight(q, p, 1);
  }
  bool Active(int /*event*/, double /*t*/, const double* y, const double* /*z*/,
              const double* /*p*/) const {
    return y[passive_biped::kAlpha] > 0;
  }
  template <typename T>
  bool Jump(int /*event*/, double /*t*/, const T* y_minus, const double* /*z_minus*/,
            const double* p, T* y_plus, double* /*z_plus*/) const {
    passive_biped::Touchdown<T> td;
    TouchdownImpact(y_minus, p, &td);
    for (int i = 0; i < 4; ++i) y_plus[i] = td.y_plus[i];
    return true;
  }

  // The touchdown jump map with its intermediate values. On a failed impact
  // solve (never for valid parameters) y_plus is NaN and status says why.
  template <typename T>
  void TouchdownImpact(const T* y, const double* p, passive_biped::Touchdown<T>* td) const {
    using namespace passive_biped;
    const T q[2] = {y[kGamma], y[kAlpha]};
    const T dq[2] = {y[kDGamma], y[kDAlpha]};
    std::array<Stance::BodyMotion<T>, 3> bodies;
    stance_.Bodies(q, dq, p, &bodies);  // hip velocity from the rolling of the old stance foot
    td->q_f << bodies[0].position[0], bodies[0].position[1], y[kGamma] + y[kAlpha], -y[kAlpha];
    td->dq_f_minus << bodies[0].velocity[0], bodies[0].velocity[1], y[kDGamma] + y[kDAlpha],
        -y[kDAlpha];
    Floating::ImpactResult<T> impact;
    // The new stance foot (contact 0 in the new labelling) strikes; the trailing foot is released
    // without a check (the model has no complementarity: README.md).
    td->status = floating_.Impact(td->q_f.data(), td->dq_f_minus.data(), p,
                                  multibody::ContactSet::Of({0}), multibody::ContactSet(), &impact);
    td->dq_f_plus = impact.dq_plus;
    td->lambda = impact.impulse[0];
    td->y_plus << td->q_f[2], td->dq_f_plus[2], td->q_f[3], td->dq_f_plus[3];
    if (td->status != multibody::ImpactStatus::kOk) {
      for (int i = 0; i < 4; ++i) td->y_plus[i] = T(std::nan(""));
    }
  }

 private:
  PassiveBipedOptions options_;
  Stance stance_;
  Floating floating_;
};

// The exact-Jacobian (Jet) path is compiled once, in passive_biped_jacobians.cc.
extern template class ModelImpl<PassiveBiped, 4, 1>;
// The mechanism's impact (multibody.h) is compiled once too: for double in
// passive_biped.cc, for the Jet path in passive_biped_jacobians.cc.
HYBRIDGAIT_EXTERN_MULTIBODY_IMPACT(passive_biped::FloatingMechanism, double);
HYBRIDGAIT_EXTERN_MULTIBODY_IMPACT(passive_biped::FloatingMechanism, ceres::Jet<double, 4>);

// The biped's picture at state y (its first four states) and parameters p (its first eight), for
// this model's drawing and the actuated variant's (defined in passive_biped_drawing.cc).
Figure PassiveBipedFigure(const double* y, const double* p);

// The model with default options, for the registry (defined in passive_biped.cc, so that the Jet
// instantiations of the model are compiled once, there).
std::unique_ptr<HybridModel> MakePassiveBiped();

}  // namespace hybridgait
