#include <cmath>
#include <complex>
#include <map>
#include <sstream>

#include "hybridgait/core/errors.h"
#include "hybridgait/pictures/curve_plot.h"
#include "hybridgait/pictures/plot.h"

namespace hybridgait {

namespace {

// Whether every multiplier but the critical one(s) lies inside the unit circle: the gait on the
// curve is stable apart from the bifurcation's own direction.
bool OthersInside(const BifurcationCurveResult& c, const BifurcationCurvePoint& p) {
  const int critical = c.type == BifurcationType::kNeimarkSacker ? 2 : 1;
  int outside_or_on = 0;
  for (Eigen::Index i = 0; i < p.multipliers.size(); ++i) {
    if (std::abs(p.multipliers(i)) >= 1 - 1e-6) ++outside_or_on;
  }
  return outside_or_on <= critical;
}

const char* const kColours[] = {"#e63946", "#2a9d8f", "#ff9f1c", "#6a4c93", "#1d3557",
                                "#8ac926", "#b5838d", "#3a86ff", "#fb5607"};

void Cross(std::ostringstream& os, double x, double y, const char* colour) {
  const double r = 5;
  os << "<path d='M" << x - r << ',' << y - r << " L" << x + r << ',' << y + r << " M" << x - r
     << ',' << y + r << " L" << x + r << ',' << y - r << "' stroke='" << colour
     << "' stroke-width='2.5'/>\n";
}

void Dot(std::ostringstream& os, double x, double y) {
  os << "<circle cx='" << x << "' cy='" << y << "' r='4' fill='white' stroke='black'/>\n";
}

}  // namespace

std::string CurveToSvg(const BifurcationCurveResult& c, const std::string& x_unit,
                       const std::string& y_unit, const std::string& title) {
  Require(!c.points.empty(), "the " + std::string(ToString(c.type)) + " curve has no points to plot");
  plot::Range xr, yr;
  for (const BifurcationCurvePoint& p : c.points) {
    xr.Add(p.parameter);
    yr.Add(p.second);
  }
  xr.Pad();
  yr.Pad();
  const double W = plot::Style::kWidth, H = 340;
  const double left = 64, right = 14, bottom = 40;
  std::ostringstream legend;
  plot::Legend key(legend, left, plot::Style::kTitleFont + 22, W - right);
  key.AddLine(plot::Line::kStable, "other multipliers inside");
  key.AddLine(plot::Line::kUnstable, "one outside");
  key.AddMarker("start", [](std::ostringstream& os, double x, double y) { Dot(os, x, y); });
  std::map<std::string, const char*> colour;
  for (const CodimTwoPoint& p : c.codim2) {
    if (colour.count(p.type)) continue;
    const char* col = kColours[colour.size() % (sizeof kColours / sizeof kColours[0])];
    colour[p.type] = col;
    key.AddMarker(p.type, [col](std::ostringstream& os, double x, double y) { Cross(os, x, y, col); });
  }
  const double top = key.bottom() + 10;
  const plot::Panel panel(left, top, W - left - right, H - top - bottom, xr, yr);
  std::ostringstream os;
  plot::OpenWithLegend(os, W, H, title, legend);
  panel.Frame(os, plot::AxisLabel(c.parameter, x_unit), plot::AxisLabel(c.second, y_unit));
  for (size_t k = 0; k + 1 < c.points.size(); ++k) {
    const BifurcationCurvePoint& a = c.points[k];
    const BifurcationCurvePoint& b = c.points[k + 1];
    const plot::Line style = OthersInside(c, a) && OthersInside(c, b) ? plot::Line::kStable
                                                                        : plot::Line::kUnstable;
    os << "<line x1='" << panel.X(a.parameter) << "' y1='" << panel.Y(a.second) << "' x2='"
       << panel.X(b.parameter) << "' y2='" << panel.Y(b.second) << "' " << plot::StrokeOf(style)
       << " stroke-linecap='round'/>\n";
  }
  Dot(os, panel.X(c.points.front().parameter), panel.Y(c.points.front().second));
  for (const CodimTwoPoint& p : c.codim2) {
    Cross(os, panel.X(p.parameter), panel.Y(p.second), colour[p.type]);
  }
  os << "</svg>\n";
  return os.str();
}

}  // namespace hybridgait
