// An optimal objective against a parameter as an SVG plot (optimal gaits along a parameter, the
// stability front): one or two series of (x, objective) points on one panel, each a line through
// its points in order with a marker at each, in the shared plot style (hybridgait/pictures/plot.h).
// A point with a non-finite coordinate (a value whose optimization failed) is left out and breaks
// its series' line.
#pragma once

#include <string>
#include <vector>

#include "hybridgait/pictures/plot.h"

namespace hybridgait {

struct ObjectiveSeries {
  std::string label;          // the legend's text
  std::vector<double> x, y;   // of equal length
  plot::Line line = plot::Line::kStable;
};

// Throws InvalidArgument if no series has a finite point, or a series' x and y differ in length.
std::string ObjectiveAlongSvg(const std::vector<ObjectiveSeries>& series, const std::string& xlabel,
                              const std::string& ylabel, const std::string& title);

}  // namespace hybridgait
