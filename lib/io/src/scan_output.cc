// Scan results as JSON, CSV and SVG, and one point as a one-line record that reads back exactly.
#include "hybridgait/io/scan_output.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "hybridgait/core/errors.h"
#include "hybridgait/io/csv.h"
#include "hybridgait/io/plot.h"

namespace hybridgait {
namespace {


// Field access for records read back: a clear message naming the field.
const Json& Field(const Json& j, const char* key) {
  Require(j.is_object() && j.contains(key), std::string("a checkpoint record: field '") + key +
                                                "' is missing; the checkpoint is damaged, delete "
                                                "it and run again without --resume");
  return j[key];
}
double Number(const Json& j) {  // null: NaN
  if (j.is_null()) return kNaN;
  Require(j.is_number(), "a checkpoint record: a number is expected; the checkpoint is damaged, delete it "
                         "and run again without --resume");
  return j.get<double>();
}
Eigen::VectorXd FromNamed(const Json& j, const std::vector<std::string>& names) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(names.size()));
  for (size_t i = 0; i < names.size(); ++i) v[static_cast<Eigen::Index>(i)] = Number(Field(j, names[i].c_str()));
  return v;
}
long Index(const Json& j, size_t n) {
  const Json& i = Field(j, "index");
  Require(i.is_number_integer() && i.get<long>() >= 0 && i.get<long>() < static_cast<long>(n),
          "a checkpoint record: index outside the grid; the checkpoint belongs to another grid, delete it "
          "and run again without --resume");
  return i.get<long>();
}

template <typename E, size_t N>
E FromName(const std::string& s, const E (&all)[N]) {
  for (E e : all) {
    if (s == ToString(e)) return e;
  }
  throw InvalidArgument("a checkpoint record: unknown status '" + s + "'; the checkpoint is damaged, delete "
                        "it and run again without --resume");
}

constexpr CycleStatus kCycleStatuses[] = {CycleStatus::kConverged, CycleStatus::kFellFromGuess,
                                          CycleStatus::kStrideFailed, CycleStatus::kSingularJacobian,
                                          CycleStatus::kMaxIterations, CycleStatus::kNoConvergence};
constexpr SweepStart kStarts[] = {SweepStart::kGuess, SweepStart::kNeighbour, SweepStart::kRetry};
constexpr BasinOutcome kOutcomes[] = {BasinOutcome::kReturns, BasinOutcome::kFalls,
                                      BasinOutcome::kOtherGait, BasinOutcome::kUndecided};
constexpr OrbitStatus kOrbitStatuses[] = {OrbitStatus::kPeriodic, OrbitStatus::kAperiodic,
                                          OrbitStatus::kFell};

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
std::string CsvNumber(double x) { return std::isfinite(x) ? FormatCsvNumber(x) : ""; }

std::string CsvLine(const std::vector<std::string>& fields) {
  std::string line;
  for (size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + fields[i];
  return line + "\n";
}

}  // namespace

// ------------------------------------------------------------------------------------ sweep

Json SweepPointToJson(const SweepResult& r, long k) {
  const SweepPoint& p = r.points[static_cast<size_t>(k)];
  Json j;
  j["index"] = k;
  Json values = Json::object();
  for (size_t a = 0; a < r.parameters.size(); ++a) values[r.parameters[a]] = p.values.size() > a ? p.values[a] : kNaN;
  j["values"] = values;
  j["status"] = ToString(p.status);
  j["start"] = ToString(p.start);
  j["iterations"] = p.iterations;
  j["stable"] = p.stable;
  j["max_abs_multiplier"] = JsonNumber(p.max_abs_multiplier);
  Json mu = Json::array();
  for (const auto& m : p.multipliers) mu.push_back(Json::array({JsonNumber(m.real()), JsonNumber(m.imag())}));
  j["multipliers"] = mu;
  j["outputs"] = NamedNumbers(r.output_names, p.outputs);
  j["state"] = NamedNumbers(r.state_names, p.state);
  j["discrete_state"] = NamedNumbers(r.discrete_state_names, p.discrete_state);
  j["message"] = p.message;
  return j;
}

long SweepPointFromJson(const Json& j, SweepResult* r) {
  const long k = Index(j, r->points.size());
  SweepPoint p;
  for (const std::string& name : r->parameters) p.values.push_back(Number(Field(Field(j, "values"), name.c_str())));
  p.status = FromName(Field(j, "status").get<std::string>(), kCycleStatuses);
  p.start = FromName(Field(j, "start").get<std::string>(), kStarts);
  p.iterations = Field(j, "iterations").get<int>();
  p.stable = Field(j, "stable").get<bool>();
  p.max_abs_multiplier = Number(Field(j, "max_abs_multiplier"));
  for (const Json& m : Field(j, "multipliers")) p.multipliers.emplace_back(Number(m.at(0)), Number(m.at(1)));
  p.outputs = FromNamed(Field(j, "outputs"), r->output_names);
  p.state = FromNamed(Field(j, "state"), r->state_names);
  p.discrete_state = FromNamed(Field(j, "discrete_state"), r->discrete_state_names);
  p.message = Field(j, "message").get<std::string>();
  r->points[static_cast<size_t>(k)] = std::move(p);
  return k;
}

Json SweepToJson(const SweepResult& r) {
  Json j;
  j["kind"] = "sweep";
  j["status"] = "complete";
  j["parameters"] = r.parameters;
  Json values = Json::object();
  for (size_t a = 0; a < r.parameters.size(); ++a) values[r.parameters[a]] = r.values[a];
  j["values"] = values;
  long converged = 0, stable = 0;
  for (const SweepPoint& p : r.points) {
    converged += p.converged();
    stable += p.stable;
  }
  j["points_total"] = r.points.size();
  j["converged"] = converged;
  j["stable"] = stable;
  Json points = Json::array();
  for (size_t k = 0; k < r.points.size(); ++k) points.push_back(SweepPointToJson(r, static_cast<long>(k)));
  j["points"] = points;
  return j;
}

std::string SweepToCsv(const SweepResult& r) {
  std::vector<std::string> head{"index"};
  for (const std::string& p : r.parameters) head.push_back(CsvField(p));
  for (const char* c : {"status", "start", "iterations", "stable", "max_abs_multiplier"}) head.push_back(c);
  for (const std::string& o : r.output_names) head.push_back(CsvField(o));
  for (const std::string& s : r.state_names) head.push_back(CsvField(s));
  std::string out = CsvLine(head);
  for (size_t k = 0; k < r.points.size(); ++k) {
    const SweepPoint& p = r.points[k];
    std::vector<std::string> row{std::to_string(k)};
    for (double v : p.values) row.push_back(CsvNumber(v));
    row.push_back(ToString(p.status));
    row.push_back(ToString(p.start));
    row.push_back(std::to_string(p.iterations));
    row.push_back(p.stable ? "1" : "0");
    row.push_back(CsvNumber(p.max_abs_multiplier));
    for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(r.output_names.size()); ++i) {
      row.push_back(p.converged() && i < p.outputs.size() ? CsvNumber(p.outputs[i]) : "");
    }
    for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(r.state_names.size()); ++i) {
      row.push_back(p.converged() && i < p.state.size() ? CsvNumber(p.state[i]) : "");
    }
    out += CsvLine(row);
  }
  return out;
}

// ------------------------------------------------------------------------------------ basin

Json BasinCellToJson(const BasinResult& r, const std::vector<std::string>& state_names, long k) {
  const BasinCell& c = r.cells[static_cast<size_t>(k)];
  const size_t nx = r.x.size();
  Json j;
  j["index"] = k;
  j[r.x_state] = r.x[static_cast<size_t>(k) % nx];
  j[r.y_state] = r.y[static_cast<size_t>(k) / nx];
  j["outcome"] = ToString(c.outcome);
  j["strides"] = c.strides;
  j["period"] = c.period;
  j["final_state"] = NamedNumbers(state_names, c.final_state);
  j["message"] = c.message;
  return j;
}

long BasinCellFromJson(const Json& j, const std::vector<std::string>& state_names, BasinResult* r) {
  const long k = Index(j, r->cells.size());
  BasinCell c;
  c.outcome = FromName(Field(j, "outcome").get<std::string>(), kOutcomes);
  c.strides = Field(j, "strides").get<int>();
  c.period = Field(j, "period").get<int>();
  c.final_state = FromNamed(Field(j, "final_state"), state_names);
  c.message = Field(j, "message").get<std::string>();
  r->cells[static_cast<size_t>(k)] = std::move(c);
  return k;
}

Json BasinToJson(const BasinResult& r, const std::vector<std::string>& state_names,
                 const Eigen::VectorXd& cycle) {
  Json j;
  j["kind"] = "basin";
  j["status"] = "complete";
  j["x_state"] = r.x_state;
  j["y_state"] = r.y_state;
  j["x"] = r.x;
  j["y"] = r.y;
  j["cycle"] = NamedNumbers(state_names, cycle);
  long counts[4] = {0, 0, 0, 0};
  for (const BasinCell& c : r.cells) ++counts[static_cast<int>(c.outcome)];
  const long n = static_cast<long>(r.cells.size());
  j["return_fraction"] = n > 0 ? static_cast<double>(counts[0]) / static_cast<double>(n) : 0.0;
  Json tally = Json::object();
  for (BasinOutcome o : kOutcomes) tally[ToString(o)] = counts[static_cast<int>(o)];
  j["counts"] = tally;
  Json cells = Json::array();
  for (long k = 0; k < n; ++k) cells.push_back(BasinCellToJson(r, state_names, k));
  j["cells"] = cells;
  return j;
}

std::string BasinToCsv(const BasinResult& r, const std::vector<std::string>& state_names) {
  std::vector<std::string> head{"index", CsvField(r.x_state), CsvField(r.y_state), "outcome",
                                "strides", "period"};
  for (const std::string& s : state_names) head.push_back(CsvField("final_" + s));
  std::string out = CsvLine(head);
  const size_t nx = r.x.size();
  for (size_t k = 0; k < r.cells.size(); ++k) {
    const BasinCell& c = r.cells[k];
    std::vector<std::string> row{std::to_string(k), CsvNumber(r.x[k % nx]), CsvNumber(r.y[k / nx]),
                                 ToString(c.outcome), std::to_string(c.strides), std::to_string(c.period)};
    for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(state_names.size()); ++i) {
      row.push_back(i < c.final_state.size() ? CsvNumber(c.final_state[i]) : "");
    }
    out += CsvLine(row);
  }
  return out;
}

// ------------------------------------------------------------------------------------ orbit diagram

Json OrbitPointToJson(const OrbitDiagramResult& r, long k) {
  const OrbitDiagramPoint& p = r.points[static_cast<size_t>(k)];
  Json j;
  j["index"] = k;
  j["value"] = p.value;
  j["status"] = ToString(p.status);
  j["period"] = p.period;
  j["strides"] = p.strides;
  Json states = Json::array();
  for (Eigen::Index c = 0; c < p.states.cols(); ++c) {
    Json col = Json::array();
    for (Eigen::Index i = 0; i < p.states.rows(); ++i) col.push_back(JsonNumber(p.states(i, c)));
    states.push_back(col);
  }
  j["states"] = states;
  j["end_state"] = NamedNumbers(r.state_names, p.end_state);
  j["end_discrete_state"] = NamedNumbers(r.discrete_state_names, p.end_discrete_state);
  j["message"] = p.message;
  return j;
}

long OrbitPointFromJson(const Json& j, OrbitDiagramResult* r) {
  const long k = Index(j, r->points.size());
  OrbitDiagramPoint p;
  p.value = Number(Field(j, "value"));
  p.status = FromName(Field(j, "status").get<std::string>(), kOrbitStatuses);
  p.period = Field(j, "period").get<int>();
  p.strides = Field(j, "strides").get<int>();
  const Json& states = Field(j, "states");
  const Eigen::Index rows = static_cast<Eigen::Index>(r->coordinates.size());
  p.states.resize(rows, static_cast<Eigen::Index>(states.size()));
  for (size_t c = 0; c < states.size(); ++c) {
    Require(states[c].is_array() && states[c].size() == r->coordinates.size(),
            "a checkpoint record: a recorded state has the wrong size; the checkpoint is damaged, delete it "
            "and run again without --resume");
    for (Eigen::Index i = 0; i < rows; ++i) p.states(i, static_cast<Eigen::Index>(c)) = Number(states[c][static_cast<size_t>(i)]);
  }
  p.end_state = FromNamed(Field(j, "end_state"), r->state_names);
  p.end_discrete_state = FromNamed(Field(j, "end_discrete_state"), r->discrete_state_names);
  p.message = Field(j, "message").get<std::string>();
  r->points[static_cast<size_t>(k)] = std::move(p);
  return k;
}

Json OrbitDiagramToJson(const OrbitDiagramResult& r) {
  Json j;
  j["kind"] = "orbit_diagram";
  j["status"] = "complete";
  j["parameter"] = r.parameter;
  j["coordinates"] = r.coordinates;
  Json tally = Json::object();
  for (OrbitStatus s : kOrbitStatuses) {
    tally[ToString(s)] = std::count_if(r.points.begin(), r.points.end(),
                                       [s](const OrbitDiagramPoint& p) { return p.status == s; });
  }
  j["counts"] = tally;
  Json points = Json::array();
  for (size_t k = 0; k < r.points.size(); ++k) points.push_back(OrbitPointToJson(r, static_cast<long>(k)));
  j["points"] = points;
  return j;
}

std::string OrbitDiagramToCsv(const OrbitDiagramResult& r) {
  std::vector<std::string> head{"index", CsvField(r.parameter), "status", "period", "stride"};
  for (const std::string& c : r.coordinates) head.push_back(CsvField(c));
  std::string out = CsvLine(head);
  for (size_t k = 0; k < r.points.size(); ++k) {
    const OrbitDiagramPoint& p = r.points[k];
    const std::vector<std::string> lead{std::to_string(k), CsvNumber(p.value), ToString(p.status),
                                        std::to_string(p.period)};
    if (p.states.cols() == 0) {
      std::vector<std::string> row = lead;
      row.push_back("");
      for (size_t i = 0; i < r.coordinates.size(); ++i) row.push_back("");
      out += CsvLine(row);
    }
    for (Eigen::Index c = 0; c < p.states.cols(); ++c) {
      std::vector<std::string> row = lead;
      row.push_back(std::to_string(c));
      for (Eigen::Index i = 0; i < p.states.rows(); ++i) row.push_back(CsvNumber(p.states(i, c)));
      out += CsvLine(row);
    }
  }
  return out;
}

// ------------------------------------------------------------------------------------ pictures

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
