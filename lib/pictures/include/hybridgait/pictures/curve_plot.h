// A two-parameter bifurcation curve as an SVG plot in the plane of its parameters: the curve
// (solid where the gait's other multipliers lie inside the unit circle, dashed where one lies
// outside), its start on the one-parameter branch, and its codimension-two points, each kind its
// own marker and legend entry; in the shared plot style (hybridgait/pictures/plot.h).
#pragma once

#include <string>

#include "hybridgait/continuation/bifurcation_curve.h"

namespace hybridgait {

// Throws InvalidArgument on a curve without points.
std::string CurveToSvg(const BifurcationCurveResult& curve, const std::string& x_unit,
                       const std::string& y_unit, const std::string& title);

}  // namespace hybridgait
