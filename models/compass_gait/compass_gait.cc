#include "compass_gait/compass_gait.h"

#include <cmath>
#include <limits>

#include "hybridgait/core/errors.h"

namespace hybridgait {

namespace {

constexpr double kDefaultSlope = 0.0525;  // rad
constexpr double kInf = std::numeric_limits<double>::infinity();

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
          Layout("parameter",
                 {Bounded({"m", "kg", 5.0, "point mass on each leg"}, 0, kInf, true),
                  Bounded({"mh", "kg", 10.0, "point mass at the hip"}, 0, kInf),
                  Bounded({"a", "m", 0.5, "foot to leg mass"}, 0, kInf, true),
                  Bounded({"b", "m", 0.5, "leg mass to hip"}, 0, kInf, true),
                  Bounded({"g", "m/s^2", 9.81, "gravity"}, 0, kInf, true),
                  Bounded({"slope", "rad", kDefaultSlope, "ground inclination, + downhill"},
                          -M_PI / 2, M_PI / 2, true, true)}),
          {{"heelstrike", Direction::kRising, 0,
            "theta_st + theta_sw rises through 0 with the swing leg in front (theta_st > "
            "theta_sw): swing foot on the ground; plastic impact, legs swap; ends the stride"}},
          {{"theta_st", "theta_sw", "dtheta_st", "dtheta_sw"},
           {"theta_st", "theta_sw", "dtheta_st", "dtheta_sw"},
           {},
           "just after heelstrike (post-impact states satisfy theta_sw = -theta_st)"},
          WalkerOutputs("m", "m/s")) {}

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

HYBRIDGAIT_INSTANTIATE_MULTIBODY_IMPACT(compass_gait::FloatingMechanism, double);

}  // namespace hybridgait
