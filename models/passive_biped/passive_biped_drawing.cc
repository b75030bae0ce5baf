// The passive biped's picture, from the model's own kinematics (passive_biped::EvaluateGeometry
// with the stance hip of StanceMechanism): the hip mass, two legs to their rolling circular feet
// (an arc of radius rFoot about each foot centre, with a mark that turns with the leg), the stance
// foot's contact point (-rFoot gamma, 0) on the ground.
#include <cmath>

#include "hybridgait/core/drawing.h"
#include "passive_biped/passive_biped.h"

namespace hybridgait {

Figure PassiveBipedFigure(const double* y, const double* p) {
  using namespace passive_biped;
  const double gamma = y[kGamma], alpha = y[kAlpha];
  multibody::Pose<double> bodies[3];
  multibody::ContactPoint<double> feet[2];
  EvaluateGeometry<double>(
      gamma, alpha,
      [&](const multibody::Vec2<double>& e) { return StanceMechanism::Hip(gamma, e, p); }, p,
      bodies, feet);
  const Eigen::Vector2d hip = bodies[0].position;
  Figure f;
  f.slope = p[kSlope];
  for (const multibody::ContactPoint<double>& foot : feet) {
    // The leg runs from the hip through the foot centre to the foot's lowest point when upright.
    const Eigen::Vector2d down(std::sin(foot.angle), -std::cos(foot.angle));
    f.Add(FigurePartKind::kLink, hip, foot.centre + foot.radius * down);
    f.Add(FigurePartKind::kFoot, foot.centre, foot.centre + foot.radius * down, foot.radius);
  }
  f.Add(FigurePartKind::kBody, hip, hip, 0.06 * p[kL0]);
  f.Stand(feet[0].centre - Eigen::Vector2d(0, feet[0].radius), hip);
  return f;
}

static Figure DrawPassiveBiped(const double* y, const double* /*z*/, const double* p) {
  return PassiveBipedFigure(y, p);
}

ModelDrawing PassiveBipedDrawing() { return {&DrawPassiveBiped, nullptr}; }

}  // namespace hybridgait
