// The bounding quadruped's picture, from the model's own kinematics (Mechanism::Frame): the main
// body as a bar between the hips, each leg as its hip actuator (a short box along the leg) and its
// prismatic series-elastic leg (a spring from the upper segment to the foot), disc feet. The frame
// is the world frame (x is not reset at the stride end), so it never moves.
#include "bounding_quadruped/bounding_quadruped.h"
#include "hybridgait/core/drawing.h"

namespace hybridgait {

static Figure DrawBoundingQuadruped(const double* y, const double* z, const double* p) {
  using namespace bounding_quadruped;
  double q[7];
  for (int i = 0; i < 7; ++i) q[i] = y[kQ[i]];
  multibody::Vec2<double> hf, hb, ef, eb;
  Mechanism::Frame(q, p, &hf, &hb, &ef, &eb);
  const Eigen::Vector2d down(0, -p[kRFoot]);
  const Eigen::Vector2d foot_f = hf + q[4] * ef, foot_b = hb + q[6] * eb;
  Figure f;
  f.slope = p[kSlope];
  f.Add(FigurePartKind::kBody, hb, hf, 0.06 * p[kL0]);
  for (const auto& leg : {std::make_pair(hf, ef), std::make_pair(hb, eb)}) {
    const Eigen::Vector2d hip = leg.first, axis = leg.second;
    const Eigen::Vector2d knee = hip + 2 * p[kL2] * axis;  // end of the upper segment
    const Eigen::Vector2d foot = hip == hf ? foot_f : foot_b;
    f.Add(FigurePartKind::kActuator, hip, hip + p[kL2] * axis, 0.03 * p[kL0]);
    f.Add(FigurePartKind::kLink, hip + p[kL2] * axis, knee);
    f.Add(FigurePartKind::kSpring, knee, foot, 0.025 * p[kL0]);
    f.Add(FigurePartKind::kFoot, foot, foot + down, p[kRFoot]);
  }
  const Eigen::Vector2d centre(q[0], q[1]);
  if (z[kPhaseF] == kStance) {
    f.Stand(foot_f + down, centre);
  } else if (z[kPhaseB] == kStance) {
    f.Stand(foot_b + down, centre);
  } else {
    f.focus = centre;
  }
  return f;
}

static Eigen::Vector2d NoShift(int, const double*, const double*, const double*) {
  return Eigen::Vector2d::Zero();
}

ModelDrawing BoundingQuadrupedDrawing() { return {&DrawBoundingQuadruped, &NoShift}; }

}  // namespace hybridgait
