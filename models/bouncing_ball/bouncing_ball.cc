#include "bouncing_ball/bouncing_ball.h"

#include <cmath>
#include <limits>
#include <string>

#include "hybridgait/core/errors.h"

namespace hybridgait {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace
BouncingBall::BouncingBall()
    : ModelImpl("bouncing_ball",
                "point mass bouncing on a rigid floor with coefficient of restitution e; "
                "closed-form impact times, Zeno accumulation for e < 1",
                Layout("continuous state", {{"h", "m", 1.0, "height above the floor"},
                                            {"v", "m/s", 0.0, "upward velocity"}}),
                Layout("discrete state", {}),
                Layout("parameter",
                       {Bounded({"g", "m/s^2", kDefaultG, "gravitational acceleration"}, 0,
                                kInf, true),
                        Bounded({"e", "1", kDefaultE, "coefficient of restitution"}, 0, 1)}),
                {{"impact", Direction::kFalling, 0,
                  "ball hits the floor: h falls through zero; v+ = -e v-, one bounce ends"}},
                SectionSpec{{"v"}, {"v"}, {"h"}, "just after impact: h = 0"}) {}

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
