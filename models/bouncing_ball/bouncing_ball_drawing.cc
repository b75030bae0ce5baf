// The bouncing ball's picture: a ball whose lowest point is at height h over flat ground. The model
// is a point; the drawn radius (0.1 in its length unit) is for display only.
#include "bouncing_ball/bouncing_ball.h"
#include "hybridgait/core/drawing.h"

namespace hybridgait {

static Figure DrawBouncingBall(const double* y, const double* /*z*/, const double* /*p*/) {
  constexpr double kRadius = 0.1;
  const Eigen::Vector2d centre(0, y[BouncingBall::kH] + kRadius);
  Figure f;
  f.Add(FigurePartKind::kBody, centre, centre, kRadius);
  f.focus = Eigen::Vector2d(0, 0.5);  // a still camera: the ball moves, the ground does not
  return f;
}

// The ball never moves along the ground.
static Eigen::Vector2d NoShift(int /*event*/, const double*, const double*, const double*) {
  return Eigen::Vector2d::Zero();
}

ModelDrawing BouncingBallDrawing() { return {&DrawBouncingBall, &NoShift}; }

}  // namespace hybridgait
