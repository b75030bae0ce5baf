// A branch as an SVG plot: the branch over the parameter and its largest multiplier.
#include "hybridgait/pictures/branch_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "hybridgait/core/errors.h"
#include "hybridgait/pictures/plot.h"
#include "hybridgait/text/atomic_file.h"
#include "hybridgait/text/json.h"

namespace hybridgait {

namespace {


}  // namespace

bool BranchPlotOptions::IsValid(std::string* why) const {
  if (width < 200 || width > 10000) {
    if (why) *why = "BranchPlotOptions::width = " + std::to_string(width) +
                    " is invalid; valid: 200..10000 px";
    return false;
  }
  if (height < 200 || height > 10000) {
    if (why) *why = "BranchPlotOptions::height = " + std::to_string(height) +
                    " is invalid; valid: 200..10000 px";
    return false;
  }
  return true;
}

namespace {

using plot::Panel;
using plot::Range;
using Style = plot::Line;

Style StyleOf(const BranchPoint& p) {
  if (!p.has_multipliers) return Style::kUnknown;
  return p.stable ? Style::kStable : Style::kUnstable;
}

}  // namespace

// Line segments through the entries (x, y) with one style per entry: a segment takes the style of
// its ends, split at its middle where they differ; an entry that is a bifurcation (is_bif) takes
// the style of its other end, so that the style changes exactly at the bifurcation.
void DrawStyled(std::ostringstream& os, const Panel& panel, const std::vector<double>& xs,
                const std::vector<double>& ys, const std::vector<Style>& styles,
                const std::vector<bool>& is_bif) {
  auto seg = [&](double x0, double y0, double x1, double y1, Style s) {
    os << "<line x1='" << panel.X(x0) << "' y1='" << panel.Y(y0) << "' x2='" << panel.X(x1)
       << "' y2='" << panel.Y(y1) << "' " << plot::StrokeOf(s) << " stroke-linecap='round'/>\n";
  };
  for (size_t k = 0; k + 1 < xs.size(); ++k) {
    if (!std::isfinite(ys[k]) || !std::isfinite(ys[k + 1])) continue;
    Style a = styles[k], b = styles[k + 1];
    if (is_bif[k]) a = b;
    if (is_bif[k + 1]) b = a;
    if (a == b) {
      seg(xs[k], ys[k], xs[k + 1], ys[k + 1], a);
    } else {
      const double xm = 0.5 * (xs[k] + xs[k + 1]), ym = 0.5 * (ys[k] + ys[k + 1]);
      seg(xs[k], ys[k], xm, ym, a);
      seg(xm, ym, xs[k + 1], ys[k + 1], b);
    }
  }
}

void BifurcationMarker(std::ostringstream& os, BifurcationType type, double px, double py) {
  const double r = 6;
  switch (type) {
    case BifurcationType::kFold:
      os << "<rect x='" << px - r << "' y='" << py - r << "' width='" << 2 * r << "' height='"
         << 2 * r << "' fill='#ff9f1c' stroke='black'/>\n";
      break;
    case BifurcationType::kPeriodDoubling:
      os << "<polygon points='" << px << ',' << py - r - 1 << ' ' << px - r << ',' << py + r << ' '
         << px + r << ',' << py + r << "' fill='#2ca02c' stroke='black'/>\n";
      break;
    case BifurcationType::kNeimarkSacker:
      os << "<polygon points='" << px << ',' << py - r - 1 << ' ' << px + r + 1 << ',' << py << ' '
         << px << ',' << py + r + 1 << ' ' << px - r - 1 << ',' << py
         << "' fill='#9467bd' stroke='black'/>\n";
      break;
    case BifurcationType::kBranchPoint:
      os << "<circle cx='" << px << "' cy='" << py << "' r='" << r
         << "' fill='#d62728' stroke='black'/>\n";
      break;
  }
}

const char* BifurcationShortName(BifurcationType t) {
  switch (t) {
    case BifurcationType::kFold: return "LP";
    case BifurcationType::kPeriodDoubling: return "PD";
    case BifurcationType::kNeimarkSacker: return "NS";
    case BifurcationType::kBranchPoint: return "BP";
  }
  return "";
}

namespace {

// What the top panel plots: output `index` of the branch or state `index`.
struct PlotQuantity {
  bool output = false;
  int index = -1;
};

// The plotted quantity of a point's data.
double Quantity(const PointData& d, PlotQuantity q) {
  const Eigen::VectorXd& v = q.output ? d.outputs : d.state;
  if (q.index >= 0 && q.index < v.size()) return v(q.index);
  return kNaN;
}

// A value interpolated in arclength between the points around s (for bifurcations read from a file
// without their data).
double AtArclength(const Branch& b, const std::vector<double>& ys, double s) {
  const auto& pts = b.points;
  for (size_t k = 0; k + 1 < pts.size(); ++k) {
    if (s >= pts[k].arclength && s <= pts[k + 1].arclength) {
      const double d = pts[k + 1].arclength - pts[k].arclength;
      const double f = d > 0 ? (s - pts[k].arclength) / d : 0;
      return ys[k] + f * (ys[k + 1] - ys[k]);
    }
  }
  return kNaN;
}

}  // namespace

std::string BranchToSvg(const Branch& b, const BranchPlotOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidArgument(why);
  Require(!b.points.empty(), "BranchToSvg: the branch has no points; nothing to plot");
  // The quantity on the top panel.
  std::string y = options.y;
  const int stride_time = b.OutputIndex("stride_time");
  const bool all_stride_times =
      stride_time >= 0 &&
      std::all_of(b.points.begin(), b.points.end(), [stride_time](const BranchPoint& p) {
        return stride_time < p.data.outputs.size() && std::isfinite(p.data.outputs(stride_time));
      });
  if (y.empty()) {
    y = all_stride_times ? "stride_time" : (b.state_names.empty() ? "" : b.state_names[0]);
  }
  std::vector<double> xs, ys, mus;
  std::vector<Style> styles;
  PlotQuantity quantity;
  if (const int k = b.OutputIndex(y); k >= 0) {
    quantity = {true, k};
  } else {
    const auto it = std::find(b.state_names.begin(), b.state_names.end(), y);
    if (it == b.state_names.end()) {
      std::vector<std::string> known = b.output_names;
      known.insert(known.end(), b.state_names.begin(), b.state_names.end());
      throw UnknownName("unknown plot quantity '" + y + "'; known: " + JoinNames(known));
    }
    quantity = {false, static_cast<int>(it - b.state_names.begin())};
  }
  Range xr, yr, mr;
  bool any_mu = false;
  for (const BranchPoint& p : b.points) {
    xs.push_back(p.parameter);
    const double v = Quantity(p.data, quantity);
    ys.push_back(v);
    mus.push_back(p.MaxAbsMultiplier());
    styles.push_back(StyleOf(p));
    xr.Add(p.parameter);
    yr.Add(v);
    mr.Add(mus.back());
    any_mu = any_mu || p.has_multipliers;
  }
  mr.Add(1.0);  // the stability boundary is always in view
  xr.Pad();
  yr.Pad();
  mr.Pad();

  const double W = options.width, H = options.height;
  const double left = 64, right = 14, gap = 18, bottom = 40;
  const std::string title = options.title.empty()
                                ? y + " along the " + b.parameter + " branch"
                                : options.title;
  // Legend: rows under the title, wrapped to the width; the panels start below it.
  std::ostringstream legend;
  plot::Legend key(legend, left, plot::Style::kTitleFont + 22, W - right);
  if (any_mu) {
    key.AddLine(Style::kStable, "stable");
    key.AddLine(Style::kUnstable, "unstable");
  } else {
    key.AddLine(Style::kUnknown, "branch (no stability data)");
  }
  for (BifurcationType t : {BifurcationType::kFold, BifurcationType::kPeriodDoubling,
                            BifurcationType::kNeimarkSacker, BifurcationType::kBranchPoint}) {
    const bool present = std::any_of(b.bifurcations.begin(), b.bifurcations.end(),
                                     [t](const Bifurcation& f) { return f.type == t; });
    if (!present) continue;
    key.AddMarker(std::string(BifurcationShortName(t)) + ": " + ToString(t),
                  [t](std::ostringstream& os, double cx, double cy) { BifurcationMarker(os, t, cx, cy); });
  }
  const double top = key.bottom() + 10;
  const double pw = W - left - right;
  const double ph_total = H - top - gap - bottom;
  const double ph1 = 0.62 * ph_total, ph2 = 0.38 * ph_total;
  const Panel p1(left, top, pw, ph1, xr, yr);
  const Panel p2(left, top + ph1 + gap, pw, ph2, xr, mr);

  std::ostringstream os;
  plot::OpenWithLegend(os, W, H, title, legend);
  // The top panel shares the x axis with the one below: its x label is written once, at the bottom.
  p1.Frame(os, "", plot::AxisLabel(y, options.y_unit));
  p2.Frame(os, plot::AxisLabel(b.parameter, options.x_unit), "max |multiplier|");
  // The drawn curve passes through the located bifurcations: they are inserted between the points
  // by arclength (a fold lies off the chord of its neighbours).
  std::vector<double> cx, cy, cm;
  std::vector<Style> cs;
  std::vector<bool> cb;
  {
    std::vector<const Bifurcation*> bifs;
    for (const Bifurcation& f : b.bifurcations) bifs.push_back(&f);
    std::sort(bifs.begin(), bifs.end(), [](const Bifurcation* l, const Bifurcation* r) {
      return l->arclength < r->arclength;
    });
    size_t next = 0;
    for (size_t k = 0; k < b.points.size(); ++k) {
      while (next < bifs.size() && k > 0 && bifs[next]->arclength < b.points[k].arclength) {
        const Bifurcation& f = *bifs[next++];
        if (f.arclength <= b.points[k - 1].arclength) continue;
        double fy = Quantity(f.data, quantity);
        if (!std::isfinite(fy)) fy = AtArclength(b, ys, f.arclength);
        double fm = f.multipliers.size() > 0 ? f.multipliers.cwiseAbs().maxCoeff() : kNaN;
        if (!std::isfinite(fm)) fm = AtArclength(b, mus, f.arclength);
        cx.push_back(f.parameter);
        cy.push_back(fy);
        cm.push_back(fm);
        cs.push_back(styles[k]);
        cb.push_back(true);
      }
      cx.push_back(xs[k]);
      cy.push_back(ys[k]);
      cm.push_back(mus[k]);
      cs.push_back(styles[k]);
      cb.push_back(false);
    }
  }
  DrawStyled(os, p1, cx, cy, cs, cb);
  if (!any_mu) {
    os << "<text x='" << left + pw / 2 << "' y='" << top + ph1 + gap + ph2 / 2
       << "' text-anchor='middle' fill='#777'>no multipliers: the problem gives no stability</text>\n";
  } else {
    os << "<line x1='" << p2.X(xr.lo) << "' y1='" << p2.Y(1) << "' x2='" << p2.X(xr.hi)
       << "' y2='" << p2.Y(1) << "' " << plot::StrokeOf(plot::Line::kReference) << "/>\n";
    os << "<text x='" << p2.X(xr.lo) + 4 << "' y='" << p2.Y(1) - 3
       << "' fill='#333'>|mu| = 1</text>\n";
    DrawStyled(os, p2, cx, cm, cs, cb);
  }
  for (size_t k = 0; k < xs.size(); ++k) {
    if (std::isfinite(ys[k])) {
      os << "<circle cx='" << p1.X(xs[k]) << "' cy='" << p1.Y(ys[k]) << "' r='1.8' fill='#333'/>\n";
    }
  }
  for (const Bifurcation& f : b.bifurcations) {
    double yv = Quantity(f.data, quantity);
    if (!std::isfinite(yv)) yv = AtArclength(b, ys, f.arclength);
    const double px = p1.X(f.parameter);
    if (std::isfinite(yv)) {
      BifurcationMarker(os, f.type, px, p1.Y(yv));
      // Labels near the right edge go to the left of the marker, so they stay inside the plot.
      const bool flip = px > left + 0.8 * pw;
      os << "<text x='" << (flip ? px - 9 : px + 9) << "' y='" << p1.Y(yv) - 8
         << "' text-anchor='" << (flip ? "end" : "start") << "'>" << BifurcationShortName(f.type) << ' '
         << plot::FormatNumber(f.parameter, 6) << "</text>\n";
    }
    double mv = f.multipliers.size() > 0 ? f.multipliers.cwiseAbs().maxCoeff() : kNaN;
    if (!std::isfinite(mv)) mv = AtArclength(b, mus, f.arclength);
    if (std::isfinite(mv)) BifurcationMarker(os, f.type, p2.X(f.parameter), p2.Y(mv));
  }
  os << "</svg>\n";
  return os.str();
}

void WriteBranchSvg(const std::string& path, const Branch& branch, const BranchPlotOptions& options) {
  WriteFileAtomically(path, BranchToSvg(branch, options));
}

}  // namespace hybridgait
