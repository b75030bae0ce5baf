// The style every hybridgait plot shares (branch and curve plots, sweep maps, basins, orbit and
// bifurcation diagrams): a paper-column size, one font, axes with labels and units, tick labels
// that do not collide, a legend that wraps, and line styles that stay apart in greyscale (stable:
// solid and thick; unstable: dashed; no stability information: dotted grey). Plots are SVG text.
#pragma once

#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace hybridgait::plot {

// Sizes [px at 96 per inch] and fonts of every plot.
struct Style {
  static constexpr int kWidth = 360;          // about one column of a two-column paper (3.75 in)
  static constexpr double kTickFont = 10;     // tick labels
  static constexpr double kLabelFont = 11;    // axis labels, legend
  static constexpr double kTitleFont = 12.5;  // title
  static constexpr double kCharWidth = 0.6;   // mean glyph width / font size (sans-serif)
};

// Text with &, <, >, ", ' escaped for XML and HTML.
std::string XmlEscape(const std::string& text);

// A number with `digits` significant digits (%g); "" if not finite.
std::string FormatNumber(double v, int digits = 6);

// "name [unit]", or "name" without a unit.
std::string AxisLabel(const std::string& name, const std::string& unit);

// "Nice" tick positions (steps 1, 2, 5 times a power of ten) covering [lo, hi], about
// target_count of them.
std::vector<double> NiceTicks(double lo, double hi, int target_count);

// Labels for ticks: the fewest significant digits that tell consecutive ticks apart.
std::vector<std::string> TickLabels(const std::vector<double>& ticks);

// The data range of one axis, padded by 5 % for display.
struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v);
  void Pad();
};

// Line styles, as SVG attributes.
enum class Line { kStable, kUnstable, kUnknown, kReference };
const char* StrokeOf(Line line);

// The opening <svg> element of a plot with a white background, and its title.
void Open(std::ostringstream& os, double width, double height, const std::string& title);
// A plot with a key: the stream set to the pictures' 6 significant digits, Open, then the legend's
// elements (what a Legend wrote into `legend`).
void OpenWithLegend(std::ostringstream& os, double width, double height, const std::string& title,
                    const std::ostringstream& legend);

// One panel: a frame, grid, ticks with labels that fit, axis labels; maps data to pixels.
class Panel {
 public:
  Panel(double left, double top, double width, double height, Range x, Range y)
      : l_(left), t_(top), w_(width), h_(height), x_(x), y_(y) {}
  double X(double v) const { return l_ + (v - x_.lo) / (x_.hi - x_.lo) * w_; }
  double Y(double v) const { return t_ + h_ - (v - y_.lo) / (y_.hi - y_.lo) * h_; }
  double left() const { return l_; }
  double top() const { return t_; }
  double width() const { return w_; }
  double height() const { return h_; }
  const Range& x() const { return x_; }
  // Writes the frame; xlabel may be empty (a panel above another with the same x axis).
  void Frame(std::ostringstream& os, const std::string& xlabel, const std::string& ylabel) const;

 private:
  double l_, t_, w_, h_;
  Range x_, y_;
};

// A legend in rows from (left, top), wrapping before `right`.
class Legend {
 public:
  Legend(std::ostringstream& os, double left, double top, double right)
      : os_(os), left_(left), x_(left), y_(top), right_(right) {}
  // A line sample and its label.
  void AddLine(Line line, const std::string& label);
  // A marker drawn by `marker(os, cx, cy)` and its label.
  template <typename Marker>
  void AddMarker(const std::string& label, Marker marker) {
    Place(18 + TextWidth(label));
    marker(os_, x_ + 6, y_);
    Text(x_ + 16, label);
    x_ += 18 + TextWidth(label) + kGap;
  }
  double bottom() const { return y_ + Style::kLabelFont; }
  static double TextWidth(const std::string& s) {
    return Style::kCharWidth * Style::kLabelFont * static_cast<double>(s.size());
  }

 private:
  static constexpr double kGap = 14;
  void Place(double width);
  void Text(double x, const std::string& label);
  std::ostringstream& os_;
  double left_, x_, y_, right_;
};

}  // namespace hybridgait::plot
