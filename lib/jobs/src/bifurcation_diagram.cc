// A bifurcation tree as one CSV (every branch's points with a branch column) and one SVG (every
// branch over the parameter, in the shared plot style).
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "hybridgait/core/errors.h"
#include "hybridgait/jobs/bifurcation_job.h"
#include "hybridgait/results/branch_output.h"
#include "hybridgait/text/csv.h"
#include "hybridgait/pictures/plot.h"

namespace hybridgait {

namespace {

std::vector<std::string> SplitLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

// Where a branch's value of `y` is: a state or an output.
struct Quantity {
  bool output = false;
  int index = -1;
  double Of(const PointData& d) const {
    const Eigen::VectorXd& v = output ? d.outputs : d.state;
    return index >= 0 && index < v.size() ? v(index) : kNaN;
  }
};

}  // namespace

std::string BifurcationTreeToCsv(const BifurcationTree& tree) {
  // Each branch through the continue CSV (BranchToCsv); the columns are the union of theirs in
  // order of appearance (branches of one model differ at most in their number of multipliers).
  std::vector<std::string> columns{"branch", "period"};
  std::vector<std::vector<std::string>> rows;
  for (const TreeBranch& tb : tree.branches) {
    if (tb.result.branch.points.empty()) continue;
    const std::vector<std::string> lines = Lines(BranchToCsv(tb.result.branch));
    if (lines.empty()) continue;
    const std::vector<std::string> header = SplitLine(lines[0]);
    std::vector<size_t> at;
    for (const std::string& name : header) {
      auto it = std::find(columns.begin() + 2, columns.end(), name);
      if (it == columns.end()) it = columns.insert(columns.end(), name);
      at.push_back(static_cast<size_t>(it - columns.begin()));
    }
    for (size_t k = 1; k < lines.size(); ++k) {
      const std::vector<std::string> cells = SplitLine(lines[k]);
      std::vector<std::string> row(columns.size());
      row[0] = std::to_string(tb.id);
      row[1] = std::to_string(tb.period);
      for (size_t i = 0; i < cells.size() && i < at.size(); ++i) row[at[i]] = cells[i];
      rows.push_back(std::move(row));
    }
  }
  for (auto& row : rows) row.resize(columns.size());
  return FormatCsvCells(columns, rows);
}

std::string BifurcationTreeToSvg(const BifurcationTree& tree, const std::string& y_name,
                                 const std::string& title, const std::string& x_unit) {
  Require(!tree.branches.empty() && !tree.branches[0].result.branch.points.empty(),
          "BifurcationTreeToSvg: the tree has no points; nothing to plot");
  const Branch& first = tree.branches[0].result.branch;
  const std::string y = y_name.empty() ? first.state_names.at(0) : y_name;
  Quantity q;
  if (const int k = first.OutputIndex(y); k >= 0) {
    q = {true, k};
  } else {
    const auto it = std::find(first.state_names.begin(), first.state_names.end(), y);
    if (it == first.state_names.end()) {
      std::vector<std::string> known = first.output_names;
      known.insert(known.end(), first.state_names.begin(), first.state_names.end());
      throw UnknownName("unknown plot quantity '" + y + "'; known: " + JoinNames(known));
    }
    q = {false, static_cast<int>(it - first.state_names.begin())};
  }
  // Per branch: the curve (from its birth point when y is a state: an output of the parent's map
  // is not the child's), styles by stability.
  struct Curve {
    std::vector<double> xs, ys;
    std::vector<plot::Line> styles;
    std::vector<bool> is_bif;
  };
  std::vector<Curve> curves;
  plot::Range xr, yr;
  std::map<BifurcationType, bool> present;
  for (const TreeBranch& tb : tree.branches) {
    Curve c;
    const Branch& b = tb.result.branch;
    if (!q.output && tb.parent >= 0 && tb.born_index >= 0) {
      const Branch& pb = tree.branches[static_cast<size_t>(tb.parent)].result.branch;
      const Bifurcation& f = pb.bifurcations[static_cast<size_t>(tb.born_index)];
      c.xs.push_back(f.parameter);
      c.ys.push_back(q.Of(f.data));
      c.styles.push_back(plot::Line::kUnknown);
      c.is_bif.push_back(true);
    }
    for (const BranchPoint& p : b.points) {
      c.xs.push_back(p.parameter);
      c.ys.push_back(q.Of(p.data));
      c.styles.push_back(!p.has_multipliers ? plot::Line::kUnknown
                                            : (p.stable ? plot::Line::kStable : plot::Line::kUnstable));
      c.is_bif.push_back(false);
    }
    for (size_t k = 0; k < c.xs.size(); ++k) {
      xr.Add(c.xs[k]);
      yr.Add(c.ys[k]);
    }
    for (const Bifurcation& f : b.bifurcations) present[f.type] = true;
    curves.push_back(std::move(c));
  }
  xr.Pad();
  yr.Pad();
  const double W = 2 * plot::Style::kWidth, H = 420;
  const double left = 64, right = 14, bottom = 40;
  std::ostringstream legend;
  plot::Legend key(legend, left, plot::Style::kTitleFont + 22, W - right);
  key.AddLine(plot::Line::kStable, "stable");
  key.AddLine(plot::Line::kUnstable, "unstable");
  for (const auto& [t, yes] : present) {
    const BifurcationType type = t;
    key.AddMarker(std::string(BifurcationShortName(type)) + ": " + ToString(type),
                  [type](std::ostringstream& os, double cx, double cy) {
                    BifurcationMarker(os, type, cx, cy);
                  });
  }
  const double top = key.bottom() + 10;
  const plot::Panel panel(left, top, W - left - right, H - top - bottom, xr, yr);
  std::ostringstream os;
  plot::OpenWithLegend(os, W, H, title, legend);
  panel.Frame(os, plot::AxisLabel(first.parameter, x_unit), y);
  for (size_t i = 0; i < curves.size(); ++i) {
    const Curve& c = curves[i];
    DrawStyled(os, panel, c.xs, c.ys, c.styles, c.is_bif);
    // The branch's period at its far end.
    for (size_t k = c.xs.size(); k-- > 0;) {
      if (!std::isfinite(c.ys[k])) continue;
      os << "<text x='" << panel.X(c.xs[k]) + 3 << "' y='" << panel.Y(c.ys[k]) - 4
         << "' font-size='9' fill='#333'>P" << tree.branches[i].period << "</text>\n";
      break;
    }
  }
  for (const TreeBranch& tb : tree.branches) {
    for (const Bifurcation& f : tb.result.branch.bifurcations) {
      const double v = q.Of(f.data);
      if (std::isfinite(v) && std::isfinite(f.parameter)) {
        BifurcationMarker(os, f.type, panel.X(f.parameter), panel.Y(v));
      }
    }
  }
  os << "</svg>\n";
  return os.str();
}

}  // namespace hybridgait
