#include <cmath>
#include <sstream>

#include "hybridgait/core/errors.h"
#include "hybridgait/pictures/objective_plot.h"
#include "hybridgait/pictures/plot.h"

namespace hybridgait {

namespace {

bool Finite(double x, double y) { return std::isfinite(x) && std::isfinite(y); }

void Marker(std::ostringstream& os, double x, double y) {
  os << "<circle cx='" << x << "' cy='" << y << "' r='3.5' fill='white' stroke='black'/>\n";
}

}  // namespace

std::string ObjectiveAlongSvg(const std::vector<ObjectiveSeries>& series, const std::string& xlabel,
                              const std::string& ylabel, const std::string& title) {
  plot::Range xr, yr;
  int finite = 0;
  for (const ObjectiveSeries& s : series) {
    Require(s.x.size() == s.y.size(), "the series '" + s.label + "' has " +
                                          std::to_string(s.x.size()) + " x values and " +
                                          std::to_string(s.y.size()) + " y values; give one each");
    for (size_t k = 0; k < s.x.size(); ++k) {
      if (!Finite(s.x[k], s.y[k])) continue;
      xr.Add(s.x[k]);
      yr.Add(s.y[k]);
      ++finite;
    }
  }
  Require(finite > 0, "the plot '" + title + "' has no finite point to show");
  xr.Pad();
  yr.Pad();
  const double W = plot::Style::kWidth, H = 300;
  const double left = 64, right = 14, bottom = 40;
  std::ostringstream legend;
  plot::Legend key(legend, left, plot::Style::kTitleFont + 22, W - right);
  for (const ObjectiveSeries& s : series) key.AddLine(s.line, s.label);
  const double top = key.bottom() + 10;
  const plot::Panel panel(left, top, W - left - right, H - top - bottom, xr, yr);
  std::ostringstream os;
  plot::OpenWithLegend(os, W, H, title, legend);
  panel.Frame(os, xlabel, ylabel);
  for (const ObjectiveSeries& s : series) {
    for (size_t k = 0; k + 1 < s.x.size(); ++k) {
      if (!Finite(s.x[k], s.y[k]) || !Finite(s.x[k + 1], s.y[k + 1])) continue;
      os << "<line x1='" << panel.X(s.x[k]) << "' y1='" << panel.Y(s.y[k]) << "' x2='"
         << panel.X(s.x[k + 1]) << "' y2='" << panel.Y(s.y[k + 1]) << "' "
         << plot::StrokeOf(s.line) << " stroke-linecap='round'/>\n";
    }
    for (size_t k = 0; k < s.x.size(); ++k) {
      if (Finite(s.x[k], s.y[k])) Marker(os, panel.X(s.x[k]), panel.Y(s.y[k]));
    }
  }
  os << "</svg>\n";
  return os.str();
}

}  // namespace hybridgait
