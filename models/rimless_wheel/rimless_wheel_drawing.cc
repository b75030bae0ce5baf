// The rimless wheel's picture: spokes of length l at spacing 2 alpha from the hub, the stance
// spoke's foot at the drawing frame's origin (README.md beside this file: theta is the stance
// spoke's angle from the vertical, so theta - slope is its angle from the slope normal).
#include <cmath>

#include "hybridgait/core/drawing.h"
#include "rimless_wheel/rimless_wheel.h"

namespace hybridgait {

static Figure DrawRimlessWheel(const double* y, const double* /*z*/, const double* p) {
  using W = RimlessWheel;
  const double l = p[W::kL], alpha = p[W::kAlpha], psi = y[W::kTheta] - p[W::kSlope];
  const Eigen::Vector2d foot(0, 0), hub = l * Eigen::Vector2d(std::sin(psi), std::cos(psi));
  const int spokes = std::max(1, static_cast<int>(std::floor(M_PI / alpha + 1e-9)));
  Figure f;
  f.slope = p[W::kSlope];
  for (int k = 0; k < spokes; ++k) {
    const double a = psi - 2.0 * alpha * k;  // spoke k's angle from the slope normal
    const Eigen::Vector2d tip = hub - l * Eigen::Vector2d(std::sin(a), std::cos(a));
    f.Add(FigurePartKind::kLink, hub, tip);
    f.Add(FigurePartKind::kFoot, tip, tip);
  }
  f.Add(FigurePartKind::kBody, hub, hub, 0.1 * l);
  f.Stand(foot, hub);
  return f;
}

ModelDrawing RimlessWheelDrawing() { return {&DrawRimlessWheel, nullptr}; }

}  // namespace hybridgait
