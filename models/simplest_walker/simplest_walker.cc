#include "simplest_walker/simplest_walker.h"

#include <cmath>

namespace hybridgait {
namespace {

// The published fixed point is given on the section's free coordinates; the dependent ones follow
// from it exactly as CompleteSection computes them, so the default state lies on the section.
double DefaultPhi() { return 2.0 * SimplestWalker::kStableTheta; }
double DefaultDPhi() {
  return (1.0 - std::cos(2.0 * SimplestWalker::kStableTheta)) * SimplestWalker::kStableDTheta;
}

}  // namespace

SimplestWalker::SimplestWalker()
    : ModelImpl(
          "simplest_walker",
          "Garcia et al. 1998 simplest walking model: point-mass hip, massless legs, passive "
          "walking down a slope (l = g = M = 1)",
          Layout("continuous state",
                 {{"theta", "rad", kStableTheta,
                   "stance-leg angle from the slope normal; > 0 just after heelstrike"},
                  {"dtheta", "rad/sqrt(l/g)", kStableDTheta, "stance-leg angular rate"},
                  {"phi", "rad", DefaultPhi(), "angle from the stance leg to the swing leg"},
                  {"dphi", "rad/sqrt(l/g)", DefaultDPhi(), "inter-leg angular rate"}}),
          Layout("discrete state", {}),
          Layout("parameter",
                 {Bounded({"slope", "rad", kDefaultSlope, "ground slope (gamma), positive downhill"},
                          -M_PI / 2, M_PI / 2, true, true)}),
          {{"heelstrike", Direction::kRising, 0,
            "swing foot hits the ground: phi - 2 theta rises through zero with theta < 0 "
            "(mid-swing scuffing is ignored); legs swap, the stride ends"}},
          SectionSpec{{"theta", "dtheta"},
                      {"theta", "dtheta"},
                      {"phi", "dphi"},
                      "just after heelstrike: phi = 2 theta, dphi = (1 - cos 2 theta) dtheta"},
          WalkerOutputs("l", "sqrt(g*l)")) {}

std::optional<double> SimplestWalker::MechanicalEnergy(const double* y, const double* /*z*/,
                                                       const double* p) const {
  return 0.5 * y[kDTheta] * y[kDTheta] + std::cos(y[kTheta] - p[kSlope]);
}

double SimplestWalker::StrideLength(const double* y_minus, const double* /*z_minus*/,
                                                   const double* /*p*/) const {
  return 2.0 * std::sin(std::abs(y_minus[kTheta]));
}

std::unique_ptr<HybridModel> MakeSimplestWalker() { return std::make_unique<SimplestWalker>(); }

}  // namespace hybridgait
