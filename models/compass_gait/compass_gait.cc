#include "compass_gait/compass_gait.h"

#include <cmath>
#include <sstream>

#include "hybridgait/core/errors.h"

namespace hybridgait {

namespace {

constexpr double kDefaultSlope = 0.0525;  // rad

}  // namespace

CompassGait::CompassGait()
    : ModelImpl(
          "compass_gait",
          "compass-gait walker: two rigid legs with point masses, a hip mass, point feet, on a "
          "slope",
          Layout("continuous state",
                 {{"theta_st", "rad", -kDefaultSlope,
                   "stance leg, foot-to-hip direction from the slope normal, + when the hip is "
                   "ahead of the foot"},
                  {"theta_sw", "rad", -kDefaultSlope, "swing leg, same convention"},
                  {"dtheta_st", "rad/s", 0.4, "rate of theta_st"},
                  {"dtheta_sw", "rad/s", -2.0, "rate of theta_sw"}}),
          Layout("discrete state", {}),
          Layout("parameter", {{"m", "kg", 5.0, "point mass on each leg"},
                               {"mh", "kg", 10.0, "point mass at the hip"},
                               {"a", "m", 0.5, "foot to leg mass"},
                               {"b", "m", 0.5, "leg mass to hip"},
                               {"g", "m/s^2", 9.81, "gravity"},
                               {"slope", "rad", kDefaultSlope, "ground inclination, + downhill"}}),
          {{"heelstrike", Direction::kRising, 0,
            "theta_st + theta_sw rises through 0 with the swing leg in front (theta_st > "
            "theta_sw): swing foot on the ground; plastic impact, legs swap; ends the stride"}},
          {{"theta_st", "theta_sw", "dtheta_st", "dtheta_sw"},
           {"theta_st", "theta_sw", "dtheta_st", "dtheta_sw"},
           {},
           "just after heelstrike (post-impact states satisfy theta_sw = -theta_st)"},
          WalkerOutputs("m", "m/s")) {}

void CompassGait::CheckParameters(const double* p) const {
  using namespace compass_gait;
  HybridModel::CheckParameters(p);
  auto fail = [&](const char* name, double value, const char* range) {
    std::ostringstream s;
    s << "parameter " << name << " = " << value << " of model compass_gait is out of range; use "
      << range;
    throw InvalidArgument(s.str());
  };
  if (!(p[kM] > 0)) fail("m", p[kM], "m > 0 kg");
  if (!(p[kMh] >= 0)) fail("mh", p[kMh], "mh >= 0 kg");
  if (!(p[kA] > 0)) fail("a", p[kA], "a > 0 m");
  if (!(p[kB] > 0)) fail("b", p[kB], "b > 0 m");
  if (!(p[kG] > 0)) fail("g", p[kG], "g > 0 m/s^2");
  if (!(std::fabs(p[kSlope]) < M_PI / 2)) fail("slope", p[kSlope], "|slope| < pi/2 rad");
}

std::optional<double> CompassGait::MechanicalEnergy(const double* y, const double* /*z*/,
                                                    const double* p) const {
  using namespace compass_gait;
  const double q[2] = {y[kThetaSt], y[kThetaSw]};
  const double dq[2] = {y[kDThetaSt], y[kDThetaSw]};
  return stance_.KineticEnergy(q, dq, p) + stance_.PotentialEnergy(q, p);
}

double CompassGait::StrideLength(const double* y_minus, const double* /*z_minus*/,
                                                const double* p) const {
  using namespace compass_gait;
  const double q[2] = {y_minus[kThetaSt], y_minus[kThetaSw]};
  return stance_.ContactPosition(q, p, 1)[0] - stance_.ContactPosition(q, p, 0)[0];
}

std::unique_ptr<HybridModel> MakeCompassGait() { return std::make_unique<CompassGait>(); }

}  // namespace hybridgait
