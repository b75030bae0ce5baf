#include "hybridgait/io/branch_output.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "hybridgait/core/errors.h"
#include "hybridgait/io/atomic_file.h"
#include "hybridgait/io/csv.h"

namespace hybridgait {

namespace {

// Json is ordered (io/json.h), so states keep their layout order in the file and after reading it
// back.
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Json Number(double v) { return JsonNumber(v); }

Json Multipliers(const Eigen::VectorXcd& mu) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < mu.size(); ++i) a.push_back({mu(i).real(), mu(i).imag()});
  return a;
}

Json Named(const std::vector<std::string>& names, const Eigen::VectorXd& v) {
  Json o = Json::object();
  for (size_t i = 0; i < names.size() && static_cast<Eigen::Index>(i) < v.size(); ++i) {
    o[names[i]] = Number(v(static_cast<Eigen::Index>(i)));
  }
  return o;
}

Json Vector(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(Number(v(i)));
  return a;
}

[[noreturn]] void Malformed(const std::string& source, const std::string& what) {
  throw InvalidArgument(source + ": " + what +
                        "; expected the JSON written by 'hybridgait continue --json' or "
                        "WriteBranchJson");
}

const Json& Field(const Json& o, const char* key, const std::string& source,
                  const std::string& where) {
  if (!o.is_object() || !o.contains(key)) Malformed(source, "missing field '" + where + key + "'");
  return o.at(key);
}

double ReadNumber(const Json& v, const std::string& source, const std::string& where) {
  if (v.is_null()) return kNaN;
  if (!v.is_number()) Malformed(source, "field '" + where + "' is not a number");
  return v.get<double>();
}

double OptionalNumber(const Json& o, const char* key, double fallback, const std::string& source,
                      const std::string& where) {
  if (!o.contains(key)) return fallback;
  return ReadNumber(o.at(key), source, where + key);
}

Eigen::VectorXcd ReadMultipliers(const Json& a, const std::string& source, const std::string& where) {
  if (!a.is_array()) Malformed(source, "field '" + where + "' is not an array of [re, im]");
  Eigen::VectorXcd mu(static_cast<Eigen::Index>(a.size()));
  for (size_t i = 0; i < a.size(); ++i) {
    const Json& c = a[i];
    if (!c.is_array() || c.size() != 2 || !c[0].is_number() || !c[1].is_number()) {
      Malformed(source, "field '" + where + "[" + std::to_string(i) + "]' is not [re, im]");
    }
    mu(static_cast<Eigen::Index>(i)) = {c[0].get<double>(), c[1].get<double>()};
  }
  return mu;
}

Eigen::VectorXd ReadNamed(const Json& o, const std::vector<std::string>& names,
                          const std::string& source, const std::string& where) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(names.size()));
  for (size_t i = 0; i < names.size(); ++i) {
    v(static_cast<Eigen::Index>(i)) =
        ReadNumber(Field(o, names[i].c_str(), source, where), source, where + names[i]);
  }
  return v;
}

// A CSV cell: empty where the value is not defined.
std::string Cell(double v) { return std::isfinite(v) ? FormatCsvNumber(v) : std::string(); }

// A number for a plot label.
std::string Fmt(double v, int digits = 6) {
  if (!std::isfinite(v)) return "";
  std::ostringstream os;
  os << std::setprecision(digits) << v;
  return os.str();
}

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

BranchDocument MakeBranchDocument(const ContinuationResult& result, const std::string& model,
                                  const std::map<std::string, double>& parameters) {
  BranchDocument doc;
  doc.model = model;
  doc.parameters = parameters;
  doc.status = ToString(result.status);
  doc.message = result.message;
  doc.counters = result.counters;
  doc.branch = result.branch;
  return doc;
}

std::string BranchToJson(const BranchDocument& doc) { return DumpJson(BranchToJsonDocument(doc)); }

Json BranchToJsonDocument(const BranchDocument& doc) {
  const Branch& b = doc.branch;
  Json j;
  j["model"] = doc.model;
  j["parameter"] = b.parameter;
  j["status"] = doc.status;
  j["message"] = doc.message;
  Json params = Json::object();
  for (const auto& [name, value] : doc.parameters) params[name] = Number(value);
  j["parameters"] = params;
  j["unknowns"] = b.unknown_names;
  j["parameter_weight"] = b.parameter_weight;
  Json points = Json::array();
  for (const BranchPoint& p : b.points) {
    Json q;
    q["value"] = p.parameter;
    q["state"] = Named(b.state_names, p.data.state);
    q["unknowns"] = Named(b.unknown_names, p.x);
    q["stride_time"] = Number(p.data.stride_time);
    q["speed"] = Number(p.data.speed);
    q["multipliers"] = Multipliers(p.multipliers);
    q["max_abs_multiplier"] = Number(p.MaxAbsMultiplier());
    q["stable"] = p.has_multipliers ? Json(p.stable) : Json(nullptr);
    q["arclength"] = p.arclength;
    q["step"] = p.step;
    q["tangent"] = Vector(p.tangent);
    q["residual"] = p.residual_norm;
    q["iterations"] = p.corrector_iterations;
    points.push_back(std::move(q));
  }
  j["points"] = std::move(points);
  Json bifs = Json::array();
  for (const Bifurcation& f : b.bifurcations) {
    Json q;
    q["type"] = ToString(f.type);
    q["value"] = f.parameter;
    q["index"] = f.index;
    q["located"] = f.located;
    q["value_low"] = f.parameter_low;
    q["value_high"] = f.parameter_high;
    q["arclength"] = f.arclength;
    q["unknowns"] = Named(b.unknown_names, f.x);
    q["state"] = Named(b.state_names, f.data.state);
    q["stride_time"] = Number(f.data.stride_time);
    q["speed"] = Number(f.data.speed);
    q["multipliers"] = Multipliers(f.multipliers);
    bifs.push_back(std::move(q));
  }
  j["bifurcations"] = std::move(bifs);
  const ContinuationCounters& c = doc.counters;
  j["counters"] = {{"points", c.points},
                   {"steps_rejected", c.steps_rejected},
                   {"corrector_iterations", c.corrector_iterations},
                   {"residual_evaluations", c.residual_evaluations},
                   {"jacobian_evaluations", c.jacobian_evaluations},
                   {"location_corrections", c.location_corrections},
                   {"strides", c.strides}};
  return j;
}

BranchDocument BranchFromJson(const std::string& text, const std::string& source) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    Malformed(source, std::string("not valid JSON (") + e.what() + ")");
  }
  if (!j.is_object()) Malformed(source, "the document is not a JSON object");
  BranchDocument doc;
  Branch& b = doc.branch;
  auto str = [&](const char* key) -> std::string {
    const Json& v = Field(j, key, source, "");
    if (!v.is_string()) Malformed(source, std::string("field '") + key + "' is not a string");
    return v.get<std::string>();
  };
  doc.model = j.contains("model") && j["model"].is_string() ? j["model"].get<std::string>() : "";
  b.parameter = str("parameter");
  doc.status = j.contains("status") && j["status"].is_string() ? j["status"].get<std::string>() : "";
  doc.message =
      j.contains("message") && j["message"].is_string() ? j["message"].get<std::string>() : "";
  if (j.contains("parameters")) {
    const Json& ps = j["parameters"];
    if (!ps.is_object()) Malformed(source, "field 'parameters' is not an object");
    for (const auto& [name, value] : ps.items()) {
      doc.parameters[name] = ReadNumber(value, source, "parameters." + name);
    }
  }
  b.parameter_weight = OptionalNumber(j, "parameter_weight", 1.0, source, "");
  const Json& points = Field(j, "points", source, "");
  if (!points.is_array()) Malformed(source, "field 'points' is not an array");
  // State names from the first point's "state" (ordered as written); unknown names from the
  // top-level list, or, for a document that has none, the state names.
  if (!points.empty()) {
    const Json& state = Field(points[0], "state", source, "points[0].");
    if (!state.is_object()) Malformed(source, "field 'points[0].state' is not an object");
    for (const auto& item : state.items()) b.state_names.push_back(item.key());
  }
  if (j.contains("unknowns")) {
    const Json& u = j["unknowns"];
    if (!u.is_array()) Malformed(source, "field 'unknowns' is not an array of names");
    for (const Json& name : u) {
      if (!name.is_string()) Malformed(source, "field 'unknowns' is not an array of names");
      b.unknown_names.push_back(name.get<std::string>());
    }
  } else {
    b.unknown_names = b.state_names;
  }
  for (size_t k = 0; k < points.size(); ++k) {
    const Json& q = points[k];
    const std::string where = "points[" + std::to_string(k) + "].";
    BranchPoint p;
    p.parameter = ReadNumber(Field(q, "value", source, where), source, where + "value");
    const Json& state = Field(q, "state", source, where);
    p.data.state = ReadNamed(state, b.state_names, source, where + "state.");
    p.x = q.contains("unknowns") ? ReadNamed(q["unknowns"], b.unknown_names, source,
                                             where + "unknowns.")
                                 : ReadNamed(state, b.unknown_names, source, where + "state.");
    p.data.stride_time = OptionalNumber(q, "stride_time", kNaN, source, where);
    p.data.speed = OptionalNumber(q, "speed", kNaN, source, where);
    if (q.contains("multipliers")) {
      p.multipliers = ReadMultipliers(q["multipliers"], source, where + "multipliers");
    }
    p.has_multipliers = q.contains("stable") && q["stable"].is_boolean();
    p.stable = p.has_multipliers && q["stable"].get<bool>();
    p.arclength = OptionalNumber(q, "arclength", 0.0, source, where);
    p.step = OptionalNumber(q, "step", 0.0, source, where);
    p.residual_norm = OptionalNumber(q, "residual", 0.0, source, where);
    if (q.contains("tangent") && q["tangent"].is_array()) {
      p.tangent.resize(static_cast<Eigen::Index>(q["tangent"].size()));
      for (size_t i = 0; i < q["tangent"].size(); ++i) {
        p.tangent(static_cast<Eigen::Index>(i)) =
            ReadNumber(q["tangent"][i], source, where + "tangent");
      }
    }
    if (q.contains("iterations") && q["iterations"].is_number_integer()) {
      p.corrector_iterations = q["iterations"].get<int>();
    }
    b.points.push_back(std::move(p));
  }
  if (j.contains("bifurcations")) {
    const Json& bifs = j["bifurcations"];
    if (!bifs.is_array()) Malformed(source, "field 'bifurcations' is not an array");
    for (size_t k = 0; k < bifs.size(); ++k) {
      const Json& q = bifs[k];
      const std::string where = "bifurcations[" + std::to_string(k) + "].";
      Bifurcation f;
      const Json& type = Field(q, "type", source, where);
      if (!type.is_string()) Malformed(source, "field '" + where + "type' is not a string");
      try {
        f.type = BifurcationTypeFromString(type.get<std::string>());
      } catch (const InvalidArgument& e) {
        Malformed(source, where + "type: " + e.what());
      }
      f.parameter = ReadNumber(Field(q, "value", source, where), source, where + "value");
      const Json& index = Field(q, "index", source, where);
      if (!index.is_number_integer()) Malformed(source, "field '" + where + "index' is not an integer");
      f.index = index.get<int>();
      f.located = q.contains("located") && q["located"].is_boolean() && q["located"].get<bool>();
      f.parameter_low = OptionalNumber(q, "value_low", f.parameter, source, where);
      f.parameter_high = OptionalNumber(q, "value_high", f.parameter, source, where);
      f.arclength = OptionalNumber(q, "arclength", 0.0, source, where);
      if (q.contains("unknowns")) {
        f.x = ReadNamed(q["unknowns"], b.unknown_names, source, where + "unknowns.");
      }
      if (q.contains("state") && q["state"].is_object() && !q["state"].empty()) {
        f.data.state = ReadNamed(q["state"], b.state_names, source, where + "state.");
      }
      f.data.stride_time = OptionalNumber(q, "stride_time", kNaN, source, where);
      f.data.speed = OptionalNumber(q, "speed", kNaN, source, where);
      if (q.contains("multipliers")) {
        f.multipliers = ReadMultipliers(q["multipliers"], source, where + "multipliers");
      }
      b.bifurcations.push_back(std::move(f));
    }
  }
  if (j.contains("counters") && j["counters"].is_object()) {
    const Json& c = j["counters"];
    auto get = [&c](const char* key, long fallback) {
      return c.contains(key) && c[key].is_number_integer() ? c[key].get<long>() : fallback;
    };
    doc.counters.points = get("points", 0);
    doc.counters.steps_rejected = get("steps_rejected", 0);
    doc.counters.corrector_iterations = get("corrector_iterations", 0);
    doc.counters.residual_evaluations = get("residual_evaluations", 0);
    doc.counters.jacobian_evaluations = get("jacobian_evaluations", 0);
    doc.counters.location_corrections = get("location_corrections", 0);
    doc.counters.strides = get("strides", -1);
  }
  return doc;
}

std::string BranchToCsv(const Branch& b) {
  Eigen::Index k_mu = 0;
  for (const BranchPoint& p : b.points) k_mu = std::max(k_mu, p.multipliers.size());
  std::ostringstream os;
  os << "index," << b.parameter;
  for (const std::string& name : b.state_names) os << ',' << name;
  os << ",stride_time,speed";
  for (Eigen::Index i = 0; i < k_mu; ++i) os << ",abs_mu_" << (i + 1);
  os << ",stable\n";
  for (size_t k = 0; k < b.points.size(); ++k) {
    const BranchPoint& p = b.points[k];
    os << k << ',' << Cell(p.parameter);
    for (size_t i = 0; i < b.state_names.size(); ++i) {
      os << ',';
      if (static_cast<Eigen::Index>(i) < p.data.state.size()) {
        os << Cell(p.data.state(static_cast<Eigen::Index>(i)));
      }
    }
    os << ',' << Cell(p.data.stride_time) << ',' << Cell(p.data.speed);
    for (Eigen::Index i = 0; i < k_mu; ++i) {
      os << ',';
      if (i < p.multipliers.size()) os << Cell(std::abs(p.multipliers(i)));
    }
    os << ',' << (p.has_multipliers ? (p.stable ? "true" : "false") : "") << '\n';
  }
  return os.str();
}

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

// "Nice" tick positions covering [lo, hi] (Heckbert, "Nice numbers for graph labels", Graphics
// Gems, 1990).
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

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void Pad() {
    if (!std::isfinite(lo)) { lo = 0; hi = 1; }
    if (hi - lo <= 1e-12 * std::max(1.0, std::abs(hi))) {
      const double d = std::max(1e-6, 0.05 * std::abs(hi));
      lo -= d;
      hi += d;
    }
    const double pad = 0.05 * (hi - lo);
    lo -= pad;
    hi += pad;
  }
};

// One panel: a frame with ticks, labels and a mapping from data to pixels.
class Panel {
 public:
  Panel(double left, double top, double width, double height, Range x, Range y)
      : l_(left), t_(top), w_(width), h_(height), x_(x), y_(y) {}
  double X(double v) const { return l_ + (v - x_.lo) / (x_.hi - x_.lo) * w_; }
  double Y(double v) const { return t_ + h_ - (v - y_.lo) / (y_.hi - y_.lo) * h_; }

  void Frame(std::ostringstream& os, const std::string& xlabel, const std::string& ylabel) const {
    os << "<rect x='" << l_ << "' y='" << t_ << "' width='" << w_ << "' height='" << h_
       << "' fill='white' stroke='#333'/>\n";
    for (double v : NiceTicks(x_.lo, x_.hi, 6)) {
      const double px = X(v);
      os << "<line x1='" << px << "' y1='" << t_ << "' x2='" << px << "' y2='" << t_ + h_
         << "' stroke='#e5e5e5'/>\n";
      os << "<text x='" << px << "' y='" << t_ + h_ + 16 << "' text-anchor='middle'>" << Fmt(v, 6)
         << "</text>\n";
    }
    for (double v : NiceTicks(y_.lo, y_.hi, 6)) {
      const double py = Y(v);
      os << "<line x1='" << l_ << "' y1='" << py << "' x2='" << l_ + w_ << "' y2='" << py
         << "' stroke='#e5e5e5'/>\n";
      os << "<text x='" << l_ - 6 << "' y='" << py + 4 << "' text-anchor='end'>" << Fmt(v, 6)
         << "</text>\n";
    }
    os << "<text x='" << l_ + w_ / 2 << "' y='" << t_ + h_ + 34 << "' text-anchor='middle'>"
       << XmlEscape(xlabel) << "</text>\n";
    os << "<text transform='translate(" << l_ - 58 << ',' << t_ + h_ / 2
       << ") rotate(-90)' text-anchor='middle'>" << XmlEscape(ylabel) << "</text>\n";
  }

 private:
  double l_, t_, w_, h_;
  Range x_, y_;
};

enum class Style { kStable, kUnstable, kUnknown };

Style StyleOf(const BranchPoint& p) {
  if (!p.has_multipliers) return Style::kUnknown;
  return p.stable ? Style::kStable : Style::kUnstable;
}

const char* StrokeOf(Style s) {
  switch (s) {
    case Style::kStable: return "stroke='#1f5fbf' stroke-width='2.5'";
    case Style::kUnstable: return "stroke='#d62728' stroke-width='1.8' stroke-dasharray='6,4'";
    case Style::kUnknown: return "stroke='#777' stroke-width='1.8'";
  }
  return "";
}

// Line segments through the entries (x, y) with one style per entry: a segment takes the style of
// its ends, split at its middle where they differ; an entry that is a bifurcation (is_bif) takes
// the style of its other end, so that the style changes exactly at the bifurcation.
void DrawStyled(std::ostringstream& os, const Panel& panel, const std::vector<double>& xs,
                const std::vector<double>& ys, const std::vector<Style>& styles,
                const std::vector<bool>& is_bif) {
  auto seg = [&](double x0, double y0, double x1, double y1, Style s) {
    os << "<line x1='" << panel.X(x0) << "' y1='" << panel.Y(y0) << "' x2='" << panel.X(x1)
       << "' y2='" << panel.Y(y1) << "' " << StrokeOf(s) << " stroke-linecap='round'/>\n";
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

void Marker(std::ostringstream& os, BifurcationType type, double px, double py) {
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
  }
}

const char* ShortName(BifurcationType t) {
  switch (t) {
    case BifurcationType::kFold: return "LP";
    case BifurcationType::kPeriodDoubling: return "PD";
    case BifurcationType::kNeimarkSacker: return "NS";
  }
  return "";
}

// The plotted quantity of a point's data: stride_time, speed or state entry `state_index`.
double Quantity(const PointData& d, const std::string& y, int state_index) {
  if (y == "stride_time") return d.stride_time;
  if (y == "speed") return d.speed;
  if (state_index >= 0 && state_index < d.state.size()) return d.state(state_index);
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
  const bool all_stride_times = std::all_of(b.points.begin(), b.points.end(), [](const BranchPoint& p) {
    return std::isfinite(p.data.stride_time);
  });
  if (y.empty()) {
    y = all_stride_times ? "stride_time" : (b.state_names.empty() ? "" : b.state_names[0]);
  }
  std::vector<double> xs, ys, mus;
  std::vector<Style> styles;
  int state_index = -1;
  if (y != "stride_time" && y != "speed") {
    const auto it = std::find(b.state_names.begin(), b.state_names.end(), y);
    if (it == b.state_names.end()) {
      std::vector<std::string> known = {"stride_time", "speed"};
      known.insert(known.end(), b.state_names.begin(), b.state_names.end());
      throw UnknownName("unknown plot quantity '" + y + "'; known: " + JoinNames(known));
    }
    state_index = static_cast<int>(it - b.state_names.begin());
  }
  Range xr, yr, mr;
  bool any_mu = false;
  for (const BranchPoint& p : b.points) {
    xs.push_back(p.parameter);
    const double v = Quantity(p.data, y, state_index);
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
  const double left = 86, right = 24, top = 66, gap = 64, bottom = 70;
  const double pw = W - left - right;
  const double ph_total = H - top - gap - bottom;
  const double ph1 = 0.6 * ph_total, ph2 = 0.4 * ph_total;
  const Panel p1(left, top, pw, ph1, xr, yr);
  const Panel p2(left, top + ph1 + gap, pw, ph2, xr, mr);

  std::ostringstream os;
  os << std::setprecision(6);
  os << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
     << "' viewBox='0 0 " << W << ' ' << H << "' font-family='sans-serif' font-size='12'>\n";
  os << "<rect width='100%' height='100%' fill='white'/>\n";
  const std::string title = options.title.empty()
                                ? y + " along the " + b.parameter + " branch"
                                : options.title;
  os << "<text x='" << W / 2 << "' y='24' text-anchor='middle' font-size='15'>" << XmlEscape(title)
     << "</text>\n";
  p1.Frame(os, b.parameter, y);
  p2.Frame(os, b.parameter, "max |multiplier|");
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
        double fy = Quantity(f.data, y, state_index);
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
       << "' y2='" << p2.Y(1) << "' stroke='black' stroke-dasharray='2,3'/>\n";
    DrawStyled(os, p2, cx, cm, cs, cb);
  }
  for (size_t k = 0; k < xs.size(); ++k) {
    if (std::isfinite(ys[k])) {
      os << "<circle cx='" << p1.X(xs[k]) << "' cy='" << p1.Y(ys[k]) << "' r='1.8' fill='#333'/>\n";
    }
  }
  for (const Bifurcation& f : b.bifurcations) {
    double yv = Quantity(f.data, y, state_index);
    if (!std::isfinite(yv)) yv = AtArclength(b, ys, f.arclength);
    const double px = p1.X(f.parameter);
    if (std::isfinite(yv)) {
      Marker(os, f.type, px, p1.Y(yv));
      // Labels near the right edge go to the left of the marker, so they stay inside the plot.
      const bool flip = px > left + 0.8 * pw;
      os << "<text x='" << (flip ? px - 9 : px + 9) << "' y='" << p1.Y(yv) - 8
         << "' text-anchor='" << (flip ? "end" : "start") << "'>" << ShortName(f.type) << ' '
         << Fmt(f.parameter, 6) << "</text>\n";
    }
    double mv = f.multipliers.size() > 0 ? f.multipliers.cwiseAbs().maxCoeff() : kNaN;
    if (!std::isfinite(mv)) mv = AtArclength(b, mus, f.arclength);
    if (std::isfinite(mv)) Marker(os, f.type, p2.X(f.parameter), p2.Y(mv));
  }
  // Legend: one row between the title and the top panel.
  os << "<g font-size='11'>\n";
  double lx = left;
  const double ly = 46;
  auto legend_line = [&](Style s, const std::string& label) {
    os << "<line x1='" << lx << "' y1='" << ly << "' x2='" << lx + 26 << "' y2='" << ly << "' "
       << StrokeOf(s) << "/>\n<text x='" << lx + 32 << "' y='" << ly + 4 << "'>" << label
       << "</text>\n";
    lx += 44 + 6.5 * static_cast<double>(label.size());
  };
  if (any_mu) {
    legend_line(Style::kStable, "stable");
    legend_line(Style::kUnstable, "unstable");
  } else {
    legend_line(Style::kUnknown, "branch (no stability data)");
  }
  for (BifurcationType t : {BifurcationType::kFold, BifurcationType::kPeriodDoubling,
                            BifurcationType::kNeimarkSacker}) {
    const bool present = std::any_of(b.bifurcations.begin(), b.bifurcations.end(),
                                     [t](const Bifurcation& f) { return f.type == t; });
    if (!present) continue;
    Marker(os, t, lx + 8, ly);
    const std::string label = std::string(ShortName(t)) + ": " + ToString(t);
    os << "<text x='" << lx + 20 << "' y='" << ly + 4 << "'>" << label << "</text>\n";
    lx += 36 + 6.5 * static_cast<double>(label.size());
  }
  os << "</g>\n</svg>\n";
  return os.str();
}

void WriteBranchJson(const std::string& path, const BranchDocument& doc) {
  WriteFileAtomically(path, BranchToJson(doc));
}

void WriteBranchCsv(const std::string& path, const Branch& branch) {
  WriteFileAtomically(path, BranchToCsv(branch));
}

void WriteBranchSvg(const std::string& path, const Branch& branch, const BranchPlotOptions& options) {
  WriteFileAtomically(path, BranchToSvg(branch, options));
}

BranchDocument ReadBranchJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InvalidArgument("cannot read branch file '" + path + "': " + std::strerror(errno) +
                          "; give the JSON written by 'hybridgait continue --json'");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return BranchFromJson(ss.str(), "'" + path + "'");
}

}  // namespace hybridgait
