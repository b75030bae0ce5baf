// Scan results as SVG pictures in the shared plot style (hybridgait/pictures/plot.h).
#include "hybridgait/pictures/scan_pictures.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "hybridgait/pictures/plot.h"

namespace hybridgait {

namespace {

using plot::Panel;
using plot::Range;

constexpr double kW = 480, kH = 400, kLeft = 64, kRight = 80, kTop = 40, kBottom = 46;

// Cell edges of a grid axis: midpoints between values, the ends half a spacing out.
std::vector<double> Edges(const std::vector<double>& v) {
  std::vector<double> e;
  if (v.size() == 1) return {v[0] - 0.5 * std::max(1e-3, std::abs(v[0]) * 0.1), v[0] + 0.5 * std::max(1e-3, std::abs(v[0]) * 0.1)};
  e.push_back(v[0] - 0.5 * (v[1] - v[0]));
  for (size_t i = 0; i + 1 < v.size(); ++i) e.push_back(0.5 * (v[i] + v[i + 1]));
  e.push_back(v.back() + 0.5 * (v.back() - v[v.size() - 2]));
  return e;
}

Range RangeOf(const std::vector<double>& edges) {
  Range r;
  for (double x : edges) r.Add(x);
  return r;
}

// A colour for t in [0, 1]: dark blue (0) through teal and green to yellow (1), readable in grey.
std::string Colour(double t) {
  t = std::clamp(t, 0.0, 1.0);
  static const double stops[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  const double s = t * 4;
  const int i = std::min(3, static_cast<int>(s));
  const double f = s - i;
  std::ostringstream os;
  os << "rgb(";
  for (int c = 0; c < 3; ++c) {
    os << static_cast<int>(std::lround(stops[i][c] + f * (stops[i + 1][c] - stops[i][c]))) << (c < 2 ? "," : ")");
  }
  return os.str();
}

void Rect(std::ostringstream& os, const Panel& p, double x0, double x1, double y0, double y1,
          const std::string& fill) {
  const double px0 = p.X(std::min(x0, x1)), px1 = p.X(std::max(x0, x1));
  const double py0 = p.Y(std::max(y0, y1)), py1 = p.Y(std::min(y0, y1));
  os << "<rect x='" << px0 << "' y='" << py0 << "' width='" << px1 - px0 << "' height='" << py1 - py0
     << "' fill='" << fill << "' stroke='none'/>\n";
}

}  // namespace

std::string SweepToSvg(const SweepResult& r, const std::string& title) {
  std::ostringstream os;
  os << std::setprecision(6);
  plot::Open(os, kW, kH, title);
  if (r.parameters.size() == 1) {
    // Line plot: max |multiplier| over the parameter, the stability boundary at 1.
    Range xr, yr;
    for (double v : r.values[0]) xr.Add(v);
    yr.Add(0);
    yr.Add(1);
    for (const SweepPoint& p : r.points) {
      if (std::isfinite(p.max_abs_multiplier)) yr.Add(std::min(p.max_abs_multiplier, 5.0));
    }
    xr.Pad();
    yr.Pad();
    const Panel panel(kLeft, kTop, kW - kLeft - 20, kH - kTop - kBottom, xr, yr);
    panel.Frame(os, r.parameters[0], "max |multiplier|");
    os << "<line x1='" << panel.X(xr.lo) << "' y1='" << panel.Y(1) << "' x2='" << panel.X(xr.hi)
       << "' y2='" << panel.Y(1) << "' " << plot::StrokeOf(plot::Line::kReference) << "/>\n";
    for (size_t k = 0; k + 1 < r.points.size(); ++k) {
      const SweepPoint &a = r.points[k], &b = r.points[k + 1];
      if (!std::isfinite(a.max_abs_multiplier) || !std::isfinite(b.max_abs_multiplier)) continue;
      os << "<line x1='" << panel.X(a.values[0]) << "' y1='" << panel.Y(std::min(a.max_abs_multiplier, 5.0))
         << "' x2='" << panel.X(b.values[0]) << "' y2='" << panel.Y(std::min(b.max_abs_multiplier, 5.0)) << "' "
         << plot::StrokeOf(a.stable && b.stable ? plot::Line::kStable : plot::Line::kUnstable) << "/>\n";
    }
    for (const SweepPoint& p : r.points) {
      if (std::isfinite(p.max_abs_multiplier)) {
        os << "<circle cx='" << panel.X(p.values[0]) << "' cy='" << panel.Y(std::min(p.max_abs_multiplier, 5.0))
           << "' r='3' fill='" << (p.stable ? "black" : "white") << "' stroke='black'/>\n";
      } else {  // no cycle found here: a cross on the axis
        const double px = panel.X(p.values[0]), py = panel.Y(yr.lo) - 6;
        os << "<path d='M" << px - 4 << ',' << py - 4 << " L" << px + 4 << ',' << py + 4 << " M" << px - 4
           << ',' << py + 4 << " L" << px + 4 << ',' << py - 4 << "' stroke='#d62728' stroke-width='1.5'/>\n";
      }
    }
    os << "<text x='" << kLeft + 4 << "' y='" << kTop - 8 << "' font-size='" << plot::Style::kLabelFont
       << "'>filled: stable, open: unstable, x: no cycle found; dotted: |mu| = 1</text>\n";
    os << "</svg>\n";
    return os.str();
  }
  // Colour map of max |multiplier| (0 to 2, clamped) over the grid, the stability boundary white.
  const std::vector<double> ex = Edges(r.values[0]), ey = Edges(r.values[1]);
  const Panel panel(kLeft, kTop, kW - kLeft - kRight, kH - kTop - kBottom, RangeOf(ex), RangeOf(ey));
  panel.Frame(os, r.parameters[0], r.parameters[1]);  // ticks and labels lie outside the cells
  const size_t n1 = r.values[0].size(), n2 = r.values[1].size();
  for (size_t j = 0; j < n2; ++j) {
    for (size_t i = 0; i < n1; ++i) {
      const SweepPoint& p = r.points[j * n1 + i];
      Rect(os, panel, ex[i], ex[i + 1], ey[j], ey[j + 1],
           std::isfinite(p.max_abs_multiplier) ? Colour(p.max_abs_multiplier / 2) : std::string("#bbbbbb"));
    }
  }
  auto stable_at = [&](size_t i, size_t j) { return r.points[j * n1 + i].stable; };
  for (size_t j = 0; j < n2; ++j) {
    for (size_t i = 0; i < n1; ++i) {
      if (i + 1 < n1 && stable_at(i, j) != stable_at(i + 1, j)) {
        os << "<line x1='" << panel.X(ex[i + 1]) << "' y1='" << panel.Y(ey[j]) << "' x2='" << panel.X(ex[i + 1])
           << "' y2='" << panel.Y(ey[j + 1]) << "' stroke='white' stroke-width='3'/>\n";
      }
      if (j + 1 < n2 && stable_at(i, j) != stable_at(i, j + 1)) {
        os << "<line x1='" << panel.X(ex[i]) << "' y1='" << panel.Y(ey[j + 1]) << "' x2='" << panel.X(ex[i + 1])
           << "' y2='" << panel.Y(ey[j + 1]) << "' stroke='white' stroke-width='3'/>\n";
      }
    }
  }
  os << "<rect x='" << panel.left() << "' y='" << panel.top() << "' width='" << panel.width() << "' height='"
     << panel.height() << "' fill='none' stroke='#333'/>\n";
  // Colour bar.
  const double bx = kW - kRight + 14, bh = panel.height();
  for (int s = 0; s < 50; ++s) {
    os << "<rect x='" << bx << "' y='" << panel.top() + bh * (1 - (s + 1) / 50.0) << "' width='14' height='"
       << bh / 50 + 0.5 << "' fill='" << Colour(s / 49.0) << "'/>\n";
  }
  for (double v : {0.0, 0.5, 1.0, 1.5, 2.0}) {
    os << "<text x='" << bx + 18 << "' y='" << panel.top() + bh * (1 - v / 2) + 3.5 << "'>" << v << "</text>\n";
  }
  os << "<text x='" << kLeft << "' y='" << kTop - 8 << "' font-size='" << plot::Style::kLabelFont
     << "'>max |multiplier| (grey: no cycle); white line: stability boundary</text>\n";
  os << "</svg>\n";
  return os.str();
}

std::string BasinToSvg(const BasinResult& r, double cycle_x, double cycle_y, const std::string& title) {
  std::ostringstream os;
  os << std::setprecision(6);
  plot::Open(os, kW, kH, title);
  const std::vector<double> ex = Edges(r.x), ey = Edges(r.y);
  const Panel panel(kLeft, kTop, kW - kLeft - 20, kH - kTop - kBottom, RangeOf(ex), RangeOf(ey));
  panel.Frame(os, r.x_state, r.y_state);
  const size_t nx = r.x.size();
  const char* fill[4] = {"#2ca02c", "#f4b6b6", "#1f77b4", "#bbbbbb"};  // returns, falls, other, undecided
  for (size_t k = 0; k < r.cells.size(); ++k) {
    const size_t i = k % nx, j = k / nx;
    Rect(os, panel, ex[i], ex[i + 1], ey[j], ey[j + 1], fill[static_cast<int>(r.cells[k].outcome)]);
  }
  os << "<rect x='" << panel.left() << "' y='" << panel.top() << "' width='" << panel.width() << "' height='"
     << panel.height() << "' fill='none' stroke='#333'/>\n";
  const double px = panel.X(cycle_x), py = panel.Y(cycle_y);
  os << "<circle cx='" << px << "' cy='" << py << "' r='5' fill='white' stroke='black' stroke-width='2'/>\n";
  os << "<text x='" << kLeft << "' y='" << kTop - 8 << "' font-size='" << plot::Style::kLabelFont
     << "'>green: returns, pink: falls, blue: other gait, grey: undecided; circle: the cycle</text>\n";
  os << "</svg>\n";
  return os.str();
}

std::string OrbitDiagramToSvg(const OrbitDiagramResult& r, const std::string& title) {
  std::ostringstream os;
  os << std::setprecision(6);
  plot::Open(os, kW, kH, title);
  Range xr, yr;
  for (const OrbitDiagramPoint& p : r.points) {
    xr.Add(p.value);
    for (Eigen::Index c = 0; c < p.states.cols(); ++c) {
      if (p.states.rows() > 0 && std::isfinite(p.states(0, c))) yr.Add(p.states(0, c));
    }
  }
  if (!(yr.lo <= yr.hi)) {  // every value fell: an empty diagram over [0, 1]
    yr.Add(0);
    yr.Add(1);
  }
  if (xr.lo == xr.hi) {
    xr.Add(xr.lo - 0.5 * std::max(1e-3, std::abs(xr.lo)));
    xr.Add(xr.hi + 0.5 * std::max(1e-3, std::abs(xr.hi)));
  }
  if (yr.lo == yr.hi) {
    yr.Add(yr.lo - 0.5 * std::max(1e-3, std::abs(yr.lo)));
    yr.Add(yr.hi + 0.5 * std::max(1e-3, std::abs(yr.hi)));
  }
  xr.Pad();
  yr.Pad();
  const Panel panel(kLeft, kTop, kW - kLeft - 20, kH - kTop - kBottom, xr, yr);
  panel.Frame(os, r.parameter, r.coordinates.empty() ? "" : r.coordinates[0]);
  for (const OrbitDiagramPoint& p : r.points) {
    const double px = panel.X(p.value);
    if (p.status == OrbitStatus::kFell) {
      const double py = panel.Y(yr.lo) - 6;
      os << "<path d='M" << px - 3 << ',' << py - 3 << " L" << px + 3 << ',' << py + 3 << " M" << px - 3 << ','
         << py + 3 << " L" << px + 3 << ',' << py - 3 << "' stroke='#d62728' stroke-width='1.2'/>\n";
      continue;
    }
    for (Eigen::Index c = 0; c < p.states.cols(); ++c) {
      if (p.states.rows() == 0 || !std::isfinite(p.states(0, c))) continue;
      os << "<circle cx='" << px << "' cy='" << panel.Y(p.states(0, c)) << "' r='1.2' fill='black'/>\n";
    }
  }
  os << "<text x='" << kLeft << "' y='" << kTop - 8 << "' font-size='" << plot::Style::kLabelFont
     << "'>section states after the transient; x: fell</text>\n";
  os << "</svg>\n";
  return os.str();
}

}  // namespace hybridgait
