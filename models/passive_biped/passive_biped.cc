#include "passive_biped/passive_biped.h"

#include <cmath>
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

Layout Parameters() {
  return Layout("parameter",
                {{"slope", "rad", M_PI / 180, "ground inclination, positive downhill"},
                 {"l_0", "l_0", 1.0, "leg length, hip to the foot arc"},
                 {"m1", "m_0", 0.2, "mass of the main body (point mass at the hip)"},
                 {"m2", "m_0", 0.4, "mass of each leg"},
                 {"l2x", "l_0", 0.5, "hip to leg CoG, along the leg axis"},
                 {"l2y", "l_0", 0.0, "hip to leg CoG, perpendicular to the leg"},
                 {"rFoot", "l_0", 0.5, "foot radius"},
                 {"j2", "m_0*l_0^2", 0.002, "inertia of each leg about its CoG"}});
}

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
  using namespace passive_biped;
  HybridModel::CheckParameters(p);
  auto fail = [&](const char* name, double value, const char* range) {
    std::ostringstream s;
    s << "parameter " << name << " = " << value << " of model passive_biped is out of range; "
      << "use " << range;
    throw InvalidArgument(s.str());
  };
  if (!(std::fabs(p[kSlope]) < M_PI / 2)) fail("slope", p[kSlope], "|slope| < pi/2 rad");
  if (!(p[kL0] > 0)) fail("l_0", p[kL0], "l_0 > 0");
  if (!(p[kM1] >= 0)) fail("m1", p[kM1], "m1 >= 0");
  if (!(p[kM2] > 0)) fail("m2", p[kM2], "m2 > 0");
  if (!(p[kRFoot] >= 0 && p[kRFoot] <= p[kL0])) fail("rFoot", p[kRFoot], "0 <= rFoot <= l_0");
  if (!(p[kJ2] >= 0)) fail("j2", p[kJ2], "j2 >= 0");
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

}  // namespace hybridgait
