// The scan layer's results as SVG pictures: the sweep's map of the largest multiplier modulus with
// its stability boundary (or a line plot for one parameter), the basin image, the orbit diagram.
//
// Nothing here depends on the schedule: the same results give the same bytes.
#pragma once

#include <string>

#include "hybridgait/scan/basin.h"
#include "hybridgait/scan/orbit_diagram.h"
#include "hybridgait/scan/sweep.h"

namespace hybridgait {

std::string SweepToSvg(const SweepResult& r, const std::string& title);
std::string BasinToSvg(const BasinResult& r, double cycle_x, double cycle_y, const std::string& title);
std::string OrbitDiagramToSvg(const OrbitDiagramResult& r, const std::string& title);

}  // namespace hybridgait
