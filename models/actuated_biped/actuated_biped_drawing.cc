// The actuated biped's picture: the passive biped's (legs, rolling feet, hip) with the hip
// actuator drawn as a box on the swing leg's first tenth, oriented along it.
#include <cmath>

#include "actuated_biped/actuated_biped.h"
#include "hybridgait/core/drawing.h"

namespace hybridgait {

static Figure DrawActuatedBiped(const double* y, const double* /*z*/, const double* p) {
  using namespace passive_biped;
  Figure f = PassiveBipedFigure(y, p);
  const double theta_sw = y[kGamma] + y[kAlpha];
  const double gamma = y[kGamma];
  multibody::Pose<double> bodies[3];
  EvaluateGeometry<double>(
      gamma, y[kAlpha],
      [&](const multibody::Vec2<double>& e) { return StanceMechanism::Hip(gamma, e, p); }, p,
      bodies, nullptr);
  const Eigen::Vector2d hip = bodies[0].position;
  const Eigen::Vector2d along(std::sin(theta_sw), -std::cos(theta_sw));
  f.Add(FigurePartKind::kActuator, hip, hip + 0.12 * p[kL0] * along, 0.035 * p[kL0]);
  return f;
}

ModelDrawing ActuatedBipedDrawing() { return {&DrawActuatedBiped, nullptr}; }

}  // namespace hybridgait
