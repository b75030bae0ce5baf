#include "passive_biped/passive_biped.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "hybridgait/core/errors.h"

namespace hybridgait {

namespace {

Layout States() {
  return Layout("continuous state",
                {{"gamma", "rad", 0.3, "stance-leg angle from the vertical (0 = straight up)"},
                 {"dgamma", "rad/sqrt(l_0/g)", -0.5, "rate of gamma"},
                 {"alpha", "rad", -0.6, "inter-leg angle, swing relative to stance"},
                 {"dalpha", "rad/sqrt(l_0/g)", 0.5, "rate of alpha"}});
}

}  // namespace

std::vector<Variable> passive_biped::ParameterVariables(double slope_default) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // rFoot <= l_0 couples two parameters: PassiveBiped::CheckParameters checks it.
  return {Bounded({"slope", "rad", slope_default, "ground inclination, positive downhill"},
                  -M_PI / 2, M_PI / 2, true, true),
          Bounded({"l_0", "l_0", 1.0, "leg length, hip to the foot arc"}, 0, kInf, true),
          Bounded({"m1", "m_0", 0.2, "mass of the main body (point mass at the hip)"}, 0, kInf),
          Bounded({"m2", "m_0", 0.4, "mass of each leg"}, 0, kInf, true),
          {"l2x", "l_0", 0.5, "hip to leg CoG, along the leg axis"},
          {"l2y", "l_0", 0.0, "hip to leg CoG, perpendicular to the leg"},
          Bounded({"rFoot", "l_0", 0.5, "foot radius"}, 0, kInf),
          Bounded({"j2", "m_0*l_0^2", 0.002, "inertia of each leg about its CoG"}, 0, kInf)};
}

void passive_biped::CheckFootRadius(const std::string& model, const double* p) {
  if (!(p[kRFoot] <= p[kL0])) {
    std::ostringstream s;
    s << "parameter rFoot = " << p[kRFoot] << " of model " << model
      << " is out of range; use 0 <= rFoot <= l_0 (l_0 = " << p[kL0] << ")";
    throw InvalidArgument(s.str());
  }
}

namespace {

Layout Parameters() { return Layout("parameter", passive_biped::ParameterVariables(M_PI / 180)); }

}  // namespace

bool PassiveBipedOptions::IsValid(std::string* why) const {
  if (!std::isfinite(touchdown_height) || std::fabs(touchdown_height) > 1e-3) {
    if (why) {
      std::ostringstream s;
      s << "PassiveBipedOptions::touchdown_height = " << touchdown_height
        << " is out of range; use a finite value in [-1e-3, 1e-3] l_0 (default 0)";
      *why = s.str();
    }
    return false;
  }
  return true;
}

static PassiveBipedOptions Checked(PassiveBipedOptions o) {
  std::string why;
  Require(o.IsValid(&why), why);
  return o;
}

PassiveBiped::PassiveBiped(PassiveBipedOptions options)
    : ModelImpl("passive_biped",
                "Remy's passive dynamic biped: point-mass hip, two legs with rolling feet, on a "
                "slope",
                States(), Layout("discrete state", {}), Parameters(),
                {{"touchdown", Direction::kRising, 0,
                  "swing-foot height falls through zero with the swing leg in front (alpha > 0); "
                  "plastic impact, legs swap; ends the stride"}},
                {{"gamma", "dgamma", "alpha", "dalpha"},
                 {"gamma", "dgamma", "alpha", "dalpha"},
                 {},
                 "just after touchdown (post-impact states satisfy alpha = -2 gamma)"},
          WalkerOutputs("l_0", "sqrt(g*l_0)")),
      options_(Checked(options)) {}

void PassiveBiped::CheckParameters(const double* p) const {
  HybridModel::CheckParameters(p);  // finiteness and the layout's ranges
  passive_biped::CheckFootRadius(name(), p);
}

std::optional<double> PassiveBiped::MechanicalEnergy(const double* y, const double* /*z*/,
                                                     const double* p) const {
  using namespace passive_biped;
  const double q[2] = {y[kGamma], y[kAlpha]};
  const double dq[2] = {y[kDGamma], y[kDAlpha]};
  return stance_.KineticEnergy(q, dq, p) + stance_.PotentialEnergy(q, p);
}

double PassiveBiped::StrideLength(const double* y_minus, const double* /*z_minus*/,
                                                 const double* p) const {
  using namespace passive_biped;
  const double gamma = y_minus[kGamma], gamma_plus = y_minus[kGamma] + y_minus[kAlpha];
  const Eigen::Vector2d e(std::sin(gamma), -std::cos(gamma)),
      e_plus(std::sin(gamma_plus), -std::cos(gamma_plus));
  return StanceMechanism::Hip(gamma, e, p)[0] - StanceMechanism::Hip(gamma_plus, e_plus, p)[0];
}

std::unique_ptr<HybridModel> MakePassiveBiped() { return std::make_unique<PassiveBiped>(); }

HYBRIDGAIT_INSTANTIATE_MULTIBODY_IMPACT(passive_biped::FloatingMechanism, double);

}  // namespace hybridgait
