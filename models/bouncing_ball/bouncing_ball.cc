#include "bouncing_ball/bouncing_ball.h"

#include <cmath>
#include <limits>
#include <string>

#include "hybridgait/core/errors.h"

namespace hybridgait {
BouncingBall::BouncingBall()
    : ModelImpl("bouncing_ball",
                "point mass bouncing on a rigid floor with coefficient of restitution e; "
                "closed-form impact times, Zeno accumulation for e < 1",
                Layout("continuous state", {{"h", "m", 1.0, "height above the floor"},
                                            {"v", "m/s", 0.0, "upward velocity"}}),
                Layout("discrete state", {}),
                Layout("parameter",
                       {{"g", "m/s^2", kDefaultG, "gravitational acceleration, > 0"},
                        {"e", "1", kDefaultE, "coefficient of restitution, in [0, 1]"}}),
                {{"impact", Direction::kFalling, 0,
                  "ball hits the floor: h falls through zero; v+ = -e v-, one bounce ends"}},
                SectionSpec{{"v"}, {"v"}, {"h"}, "just after impact: h = 0"}) {}

void BouncingBall::CheckParameters(const double* p) const {
  HybridModel::CheckParameters(p);
  Require(p[kG] > 0, "parameter 'g' of model bouncing_ball is " + NumberForMessage(p[kG], 10) +
                         " m/s^2; gravity must be > 0; set e.g. g=9.81");
  Require(p[kE] >= 0 && p[kE] <= 1,
          "parameter 'e' of model bouncing_ball is " + NumberForMessage(p[kE], 10) +
              "; the coefficient of restitution must lie in [0, 1]; set e.g. e=0.8");
}

std::optional<double> BouncingBall::MechanicalEnergy(const double* y, const double* /*z*/,
                                                     const double* p) const {
  return p[kG] * y[kH] + 0.5 * y[kV] * y[kV];
}

double BouncingBallImpactTime(int k, double h0, double v0, const double* p) {
  const double g = p[BouncingBall::kG], e = p[BouncingBall::kE];
  const double u = std::sqrt(v0 * v0 + 2.0 * g * h0);
  // e + ... + e^k, summed directly: exact for e = 1 and no cancellation for e near 1.
  double sum = 0, power = 1;
  for (int j = 1; j <= k; ++j) {
    power *= e;
    sum += power;
  }
  return (v0 + u) / g + 2.0 * u / g * sum;
}

double BouncingBallZenoTime(double h0, double v0, const double* p) {
  const double g = p[BouncingBall::kG], e = p[BouncingBall::kE];
  if (e >= 1) return std::numeric_limits<double>::infinity();
  const double u = std::sqrt(v0 * v0 + 2.0 * g * h0);
  return (v0 + u) / g + 2.0 * u / g * e / (1.0 - e);
}

std::unique_ptr<HybridModel> MakeBouncingBall() { return std::make_unique<BouncingBall>(); }

}  // namespace hybridgait
