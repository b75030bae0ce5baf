// The simplest walker's picture: unit legs from a point-mass hip, point feet (README.md beside
// this file: theta is the stance leg's angle from the slope normal, phi the swing leg's from the
// stance leg). The stance foot is the drawing frame's origin.
#include <cmath>

#include "hybridgait/core/drawing.h"
#include "simplest_walker/simplest_walker.h"

namespace hybridgait {

static Figure DrawSimplestWalker(const double* y, const double* /*z*/, const double* p) {
  using W = SimplestWalker;
  const double theta = y[W::kTheta], phi = y[W::kPhi];
  const Eigen::Vector2d foot(0, 0), hip(-std::sin(theta), std::cos(theta));
  const Eigen::Vector2d swing = hip + Eigen::Vector2d(std::sin(theta - phi), -std::cos(theta - phi));
  Figure f;
  f.slope = p[W::kSlope];
  f.Add(FigurePartKind::kLink, foot, hip);
  f.Add(FigurePartKind::kLink, hip, swing);
  f.Add(FigurePartKind::kFoot, foot, foot);
  f.Add(FigurePartKind::kFoot, swing, swing);
  f.Add(FigurePartKind::kBody, hip, hip, 0.08);
  f.Stand(foot, hip);
  return f;
}

ModelDrawing SimplestWalkerDrawing() { return {&DrawSimplestWalker, nullptr}; }

}  // namespace hybridgait
