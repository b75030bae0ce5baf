// compass_gait: the compass-gait walker (A. Goswami, B. Thuilot, B. Espiau, "Compass-like biped
// robot, Part I: Stability and bifurcation of passive gaits", INRIA RR-2996, 1996; R. Tedrake,
// "Underactuated Robotics", "Simple Models of Walking and Running"), per
// the README.md beside this file (equations, conventions, sources), built with the multibody
// layer: two rigid legs of length a + b with a point mass m at distance a from each foot, a point
// mass mh at the hip, point feet, on a slope (gravity rotated by `slope`).
//
// Continuous states y = (theta_st, theta_sw, dtheta_st, dtheta_sw): each leg's foot-to-hip
// direction from the slope normal, positive when the hip is ahead of that foot (downhill), and
// their rates [rad, rad/s]. Parameters p = (m, mh, a, b, g, slope) [kg, kg, m, m, m/s^2, rad].
// One event, `heelstrike` (rising): theta_st + theta_sw, armed while theta_st > theta_sw (swing
// leg in front); there the swing-foot height l (cos theta_st - cos theta_sw) is zero. Its jump map
// (plastic impact at the swing foot, trailing foot released, legs swap) ends
// the stride. Foot scuffing at mid-swing is ignored, as in the references.
#pragma once

#include <array>
#include <cmath>
#include <memory>

#include <Eigen/Core>

#include "hybridgait/core/model_impl.h"
#include "hybridgait/multibody/multibody.h"

namespace hybridgait {

namespace compass_gait {

enum State : int { kThetaSt = 0, kThetaSw = 1, kDThetaSt = 2, kDThetaSw = 3 };
enum Param : int { kM = 0, kMh, kA, kB, kG, kSlope, kNumParams };

// Bodies (stance-leg mass, hip, swing-leg mass) and contacts (stance foot, swing foot) for the
// stance foot at F and leg angles theta_st, theta_sw.
template <typename S>
void Geometry(const multibody::Vec2<S>& F, const S& theta_st, const S& theta_sw, const double* p,
              multibody::Pose<S>* bodies, multibody::ContactPoint<S>* contacts) {
  S s_st, c_st, s_sw, c_sw;
  multibody::SinCos(theta_st, &s_st, &c_st);
  multibody::SinCos(theta_sw, &s_sw, &c_sw);
  const multibody::Vec2<S> up_st(s_st, c_st);  // foot-to-hip, stance leg
  const multibody::Vec2<S> up_sw(s_sw, c_sw);  // foot-to-hip, swing leg
  // Leg length l = a + b as a + b along the leg: parameters combine with the kinematics' scalar
  // only, not among themselves in double (multibody/generated.h).
  const multibody::Vec2<S> hip = F + (p[kA] * up_st + p[kB] * up_st);
  if (bodies) {
    bodies[0].position = F + p[kA] * up_st;
    bodies[0].angle = -theta_st;  // point masses: orientations carry no inertia
    bodies[1].position = hip;
    bodies[1].angle = multibody::Lift<S>(0.0);
    bodies[2].position = hip - p[kB] * up_sw;
    bodies[2].angle = -theta_sw;
  }
  if (contacts) {
    contacts[0].centre = F;
    contacts[0].angle = -theta_st;
    contacts[0].radius = 0;
    contacts[1].centre = hip - (p[kA] * up_sw + p[kB] * up_sw);
    contacts[1].angle = -theta_sw;
    contacts[1].radius = 0;
  }
}

inline void Inertias(const double* p, multibody::BodyInertia* b) {
  b[0] = {p[kM], 0.0};
  b[1] = {p[kMh], 0.0};
  b[2] = {p[kM], 0.0};
}
inline Eigen::Vector2d Gravity(const double* p) {
  return p[kG] * Eigen::Vector2d(std::sin(p[kSlope]), -std::cos(p[kSlope]));
}

// Stance phase: q = (theta_st, theta_sw), stance foot pinned at the origin.
struct StanceMechanism : multibody::Mechanism<2, 3, 2> {
  static constexpr int kNumParameters = kNumParams;
  void Inertias(const double* p, multibody::BodyInertia* b) const { compass_gait::Inertias(p, b); }
  Eigen::Vector2d Gravity(const double* p) const { return compass_gait::Gravity(p); }
  template <typename S>
  void Bodies(const S* q, const double* p, multibody::Pose<S>* b) const {
    const S zero = multibody::Lift<S>(0.0);
    Geometry<S>(multibody::Vec2<S>(zero, zero), q[0], q[1], p, b, nullptr);
  }
  template <typename S>
  void Contacts(const S* q, const double* p, multibody::ContactPoint<S>* c) const {
    const S zero = multibody::Lift<S>(0.0);
    Geometry<S>(multibody::Vec2<S>(zero, zero), q[0], q[1], p, nullptr, c);
  }
};

}  // namespace compass_gait
}  // namespace hybridgait

// The stance flow's M, h from code generated at build time (multibody/generated.h).
HYBRIDGAIT_MULTIBODY_GENERATED(hybridgait::compass_gait::StanceMechanism);

namespace hybridgait {
namespace compass_gait {

// Floating base q_f = (x_F, y_F, theta_st, theta_sw) with the stance foot free, for the impact.
struct FloatingMechanism : multibody::Mechanism<4, 3, 2> {
  void Inertias(const double* p, multibody::BodyInertia* b) const { compass_gait::Inertias(p, b); }
  Eigen::Vector2d Gravity(const double* p) const { return compass_gait::Gravity(p); }
  template <typename S>
  void Bodies(const S* q, const double* p, multibody::Pose<S>* b) const {
    Geometry<S>(multibody::Vec2<S>(q[0], q[1]), q[2], q[3], p, b, nullptr);
  }
  template <typename S>
  void Contacts(const S* q, const double* p, multibody::ContactPoint<S>* c) const {
    Geometry<S>(multibody::Vec2<S>(q[0], q[1]), q[2], q[3], p, nullptr, c);
  }
};

// Intermediate values of the heelstrike jump map, for checks.
template <typename T>
struct Heelstrike {
  Eigen::Matrix<T, 4, 1> dq_f_minus;  // (dx_F, dy_F, dtheta_st, dtheta_sw), old labelling
  Eigen::Matrix<T, 4, 1> dq_f_plus;
  std::array<Eigen::Matrix<T, 2, 1>, 2> impulse;  // on the old stance foot, on the striking foot
  multibody::ContactSet closed_after;
  Eigen::Matrix<T, 4, 1> y_plus;
  multibody::ImpactStatus status = multibody::ImpactStatus::kOk;
};

}  // namespace compass_gait

class CompassGait final : public ModelImpl<CompassGait, 4, 1> {
 public:
  using Stance = multibody::Multibody<compass_gait::StanceMechanism>;
  using Floating = multibody::Multibody<compass_gait::FloatingMechanism>;

  CompassGait();

  std::optional<double> MechanicalEnergy(const double* y, const double* z,
                                         const double* p) const override;
  // Distance between the feet along the slope at heelstrike [m].
  double StrideLength(const double* y_minus, const double* z_minus, const double* p) const;
  void StrideOutputs(const StrideEnds& s, double* values) const override {
    values[1] = StrideLength(s.y_minus, s.z_minus, s.p);
  }

  const Stance& stance() const { return stance_; }
  const Floating& floating() const { return floating_; }

  template <typename T>
  void Flow(double /*t*/, const T* y, const double* /*z*/, const double* p, T* dydt) const {
    using namespace compass_gait;
    stance_.StateDerivative(y, {kThetaSt, kThetaSw}, {kDThetaSt, kDThetaSw}, p, dydt);
  }
  template <typename T>
  void Guards(double /*t*/, const T* y, const double* /*z*/, const double* /*p*/, T* g) const {
    g[0] = y[compass_gait::kThetaSt] + y[compass_gait::kThetaSw];
  }
  bool Active(int /*event*/, double /*t*/, const double* y, const double* /*z*/,
              const double* /*p*/) const {
    return y[compass_gait::kThetaSt] > y[compass_gait::kThetaSw];
  }
  template <typename T>
  bool Jump(int /*event*/, double /*t*/, const T* y_minus, const double* /*z_minus*/,
            const double* p, T* y_plus, double* /*z_plus*/) const {
    compass_gait::Heelstrike<T> hs;
    HeelstrikeImpact(y_minus, p, &hs);
    for (int i = 0; i < 4; ++i) y_plus[i] = hs.y_plus[i];
    return true;
  }

  // The heelstrike jump map with its intermediate values. The swing foot (contact 1) strikes and
  // the trailing foot (contact 0) is released without interaction, as in Goswami et al. (so the
  // map is smooth everywhere, also off the guard). That the release is physically consistent -
  // the trailing foot's impulse would pull, and released it lifts off - is what the layer's
  // complementarity solve finds on guard states (tests/multibody/compass_gait_test.cc).
  // On a failed solve y_plus is NaN and status says why.
  template <typename T>
  void HeelstrikeImpact(const T* y, const double* p, compass_gait::Heelstrike<T>* hs) const {
    using namespace compass_gait;
    const Eigen::Matrix<T, 4, 1> q_f(T(0.0), T(0.0), y[kThetaSt], y[kThetaSw]);
    hs->dq_f_minus << T(0.0), T(0.0), y[kDThetaSt], y[kDThetaSw];
    Floating::ImpactResult<T> impact;
    hs->status = floating_.Impact(q_f.data(), hs->dq_f_minus.data(), p,
                                  multibody::ContactSet::Of({1}), multibody::ContactSet(), &impact);
    hs->dq_f_plus = impact.dq_plus;
    hs->impulse = {impact.impulse[0], impact.impulse[1]};
    hs->closed_after = impact.closed_after;
    // Legs swap: the struck foot is the new stance foot.
    hs->y_plus << y[kThetaSw], y[kThetaSt], hs->dq_f_plus[3], hs->dq_f_plus[2];
    if (hs->status != multibody::ImpactStatus::kOk) {
      for (int i = 0; i < 4; ++i) hs->y_plus[i] = T(std::nan(""));
    }
  }

 private:
  Stance stance_;
  Floating floating_;
};

// The exact-Jacobian (Jet) path is compiled once, in compass_gait_jacobians.cc.
extern template class ModelImpl<CompassGait, 4, 1>;
// The mechanism's impact (multibody.h) is compiled once too: for double in
// compass_gait.cc, for the Jet path in compass_gait_jacobians.cc.
HYBRIDGAIT_EXTERN_MULTIBODY_IMPACT(compass_gait::FloatingMechanism, double);
HYBRIDGAIT_EXTERN_MULTIBODY_IMPACT(compass_gait::FloatingMechanism, ceres::Jet<double, 4>);

// The model with default options, for the registry (defined in compass_gait.cc, so that the Jet
// instantiations of the model are compiled once, there).
std::unique_ptr<HybridModel> MakeCompassGait();

}  // namespace hybridgait
