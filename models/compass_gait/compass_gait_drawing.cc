// The compass gait's picture, from the model's own kinematics (compass_gait::Geometry): two legs
// with their point masses, the hip mass, point feet; the stance foot at the drawing frame's origin.
#include "compass_gait/compass_gait.h"
#include "hybridgait/core/drawing.h"

namespace hybridgait {

static Figure DrawCompassGait(const double* y, const double* /*z*/, const double* p) {
  using namespace compass_gait;
  multibody::Pose<double> bodies[3];
  multibody::ContactPoint<double> feet[2];
  Geometry<double>(Eigen::Vector2d(0, 0), y[kThetaSt], y[kThetaSw], p, bodies, feet);
  const Eigen::Vector2d hip = bodies[1].position;
  const double l = p[kA] + p[kB];
  Figure f;
  f.slope = p[kSlope];
  f.Add(FigurePartKind::kLink, feet[0].centre, hip);
  f.Add(FigurePartKind::kLink, hip, feet[1].centre);
  f.Add(FigurePartKind::kFoot, feet[0].centre, feet[0].centre);
  f.Add(FigurePartKind::kFoot, feet[1].centre, feet[1].centre);
  f.Add(FigurePartKind::kBody, bodies[0].position, bodies[0].position, 0.03 * l);
  f.Add(FigurePartKind::kBody, bodies[2].position, bodies[2].position, 0.03 * l);
  f.Add(FigurePartKind::kBody, hip, hip, 0.06 * l);
  f.Stand(feet[0].centre, hip);
  return f;
}

ModelDrawing CompassGaitDrawing() { return {&DrawCompassGait, nullptr}; }

}  // namespace hybridgait
