#include "hybridgait/pictures/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>

namespace hybridgait::plot {

std::string XmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string FormatNumber(double v, int digits) {
  if (!std::isfinite(v)) return "";
  std::ostringstream os;
  os << std::setprecision(digits) << v;
  return os.str();
}

std::string AxisLabel(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : name + " [" + unit + "]";
}

std::vector<double> NiceTicks(double lo, double hi, int target_count) {
  const double range = hi - lo;
  const double raw = range / std::max(1, target_count - 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / mag;
  const double step = (r < 1.5 ? 1 : r < 3 ? 2 : r < 7 ? 5 : 10) * mag;
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step) {
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

std::vector<std::string> TickLabels(const std::vector<double>& ticks) {
  // Exponents only for very large or small magnitudes ("1e+01" for 10 would be the fewest digits).
  double largest = 0, smallest = std::numeric_limits<double>::infinity();
  for (double t : ticks) {
    largest = std::max(largest, std::fabs(t));
    if (t != 0) smallest = std::min(smallest, std::fabs(t));
  }
  const bool exponents = largest >= 1e6 || smallest < 1e-4;
  const double step = ticks.size() > 1 ? std::fabs(ticks[1] - ticks[0]) : 1.0;
  std::vector<std::string> labels;
  for (int digits = 1; digits <= 15; ++digits) {
    labels.clear();
    bool good = true;
    for (double t : ticks) {
      labels.push_back(FormatNumber(t, digits));
      good = good && (exponents || labels.back().find('e') == std::string::npos) &&
             std::fabs(std::stod(labels.back()) - t) <= 1e-6 * step;
    }
    for (size_t i = 1; i < labels.size(); ++i) good = good && labels[i] != labels[i - 1];
    if (good) break;
  }
  return labels;
}

void Range::Add(double v) {
  if (!std::isfinite(v)) return;
  lo = std::min(lo, v);
  hi = std::max(hi, v);
}

void Range::Pad() {
  if (!std::isfinite(lo)) {
    lo = 0;
    hi = 1;
  }
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(hi))) {
    const double d = std::max(1e-6, 0.05 * std::abs(hi));
    lo -= d;
    hi += d;
  }
  const double pad = 0.05 * (hi - lo);
  lo -= pad;
  hi += pad;
}

const char* StrokeOf(Line line) {
  switch (line) {
    case Line::kStable: return "stroke='#1f5fbf' stroke-width='2.5'";
    case Line::kUnstable: return "stroke='#d62728' stroke-width='1.6' stroke-dasharray='6,4'";
    case Line::kUnknown: return "stroke='#777' stroke-width='1.6' stroke-dasharray='1.5,3'";
    case Line::kReference: return "stroke='black' stroke-width='1' stroke-dasharray='2,3'";
  }
  return "";
}

void Open(std::ostringstream& os, double width, double height, const std::string& title) {
  os << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height
     << "' viewBox='0 0 " << width << ' ' << height << "' font-family='sans-serif' font-size='"
     << Style::kTickFont << "'>\n<rect width='100%' height='100%' fill='white'/>\n";
  if (!title.empty()) {
    os << "<text x='" << width / 2 << "' y='" << Style::kTitleFont + 6
       << "' text-anchor='middle' font-size='" << Style::kTitleFont << "'>" << XmlEscape(title)
       << "</text>\n";
  }
}

void OpenWithLegend(std::ostringstream& os, double width, double height, const std::string& title,
                    const std::ostringstream& legend) {
  os << std::setprecision(6);
  Open(os, width, height, title);
  os << legend.str();
}

void Panel::Frame(std::ostringstream& os, const std::string& xlabel,
                  const std::string& ylabel) const {
  os << "<rect x='" << l_ << "' y='" << t_ << "' width='" << w_ << "' height='" << h_
     << "' fill='white' stroke='#333'/>\n";
  // As many x ticks as their labels fit side by side with a gap of two characters.
  std::vector<double> xt;
  std::vector<std::string> xl;
  for (int target = 6; target >= 2; --target) {
    xt = NiceTicks(x_.lo, x_.hi, target);
    xl = TickLabels(xt);
    size_t longest = 0;
    for (const std::string& s : xl) longest = std::max(longest, s.size());
    const double label = Style::kCharWidth * Style::kTickFont * static_cast<double>(longest + 2);
    if (xt.size() < 2 || label * static_cast<double>(xt.size()) <= w_) break;
  }
  for (size_t i = 0; i < xt.size(); ++i) {
    const double px = X(xt[i]);
    os << "<line x1='" << px << "' y1='" << t_ << "' x2='" << px << "' y2='" << t_ + h_
       << "' stroke='#e5e5e5'/>\n";
    os << "<text x='" << px << "' y='" << t_ + h_ + Style::kTickFont + 4
       << "' text-anchor='middle'>" << xl[i] << "</text>\n";
  }
  // y ticks: at least 1.8 font heights apart.
  std::vector<double> yt;
  for (int target = 6; target >= 2; --target) {
    yt = NiceTicks(y_.lo, y_.hi, target);
    if (yt.size() < 2 || h_ / static_cast<double>(yt.size()) >= 1.8 * Style::kTickFont) break;
  }
  const std::vector<std::string> yl = TickLabels(yt);
  size_t longest = 0;
  for (const std::string& s : yl) longest = std::max(longest, s.size());
  for (size_t i = 0; i < yt.size(); ++i) {
    const double py = Y(yt[i]);
    os << "<line x1='" << l_ << "' y1='" << py << "' x2='" << l_ + w_ << "' y2='" << py
       << "' stroke='#e5e5e5'/>\n";
    os << "<text x='" << l_ - 4 << "' y='" << py + 0.35 * Style::kTickFont
       << "' text-anchor='end'>" << yl[i] << "</text>\n";
  }
  if (!xlabel.empty()) {
    os << "<text x='" << l_ + w_ / 2 << "' y='" << t_ + h_ + Style::kTickFont + Style::kLabelFont + 9
       << "' text-anchor='middle' font-size='" << Style::kLabelFont << "'>" << XmlEscape(xlabel)
       << "</text>\n";
  }
  // The y label left of the widest tick label.
  const double ylabel_x =
      l_ - 8 - Style::kCharWidth * Style::kTickFont * static_cast<double>(longest) - 4;
  os << "<text transform='translate(" << ylabel_x << ',' << t_ + h_ / 2
     << ") rotate(-90)' text-anchor='middle' font-size='" << Style::kLabelFont << "'>"
     << XmlEscape(ylabel) << "</text>\n";
}

void Legend::Place(double width) {
  if (x_ > left_ && x_ + width > right_) {
    x_ = left_;
    y_ += Style::kLabelFont + 6;
  }
}

void Legend::Text(double x, const std::string& label) {
  os_ << "<text x='" << x << "' y='" << y_ + 0.35 * Style::kLabelFont << "' font-size='"
      << Style::kLabelFont << "'>" << XmlEscape(label) << "</text>\n";
}

void Legend::AddLine(Line line, const std::string& label) {
  Place(30 + TextWidth(label));
  os_ << "<line x1='" << x_ << "' y1='" << y_ << "' x2='" << x_ + 24 << "' y2='" << y_ << "' "
      << StrokeOf(line) << "/>\n";
  Text(x_ + 28, label);
  x_ += 28 + TextWidth(label) + kGap;
}

}  // namespace hybridgait::plot
