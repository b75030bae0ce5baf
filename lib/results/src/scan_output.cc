// Scan results as JSON and CSV, and one point as a one-line record that reads back exactly.
#include "hybridgait/results/scan_output.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/name_table.h"
#include "hybridgait/text/csv.h"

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

[[noreturn]] void UnknownStatus(const std::string& s) {
  throw InvalidArgument("a checkpoint record: unknown status '" + s + "'; the checkpoint is damaged, delete "
                        "it and run again without --resume");
}

template <typename E>
E FromName(const std::string& s, const NameTable<E>& table) {
  if (const std::optional<E> e = table.Find(s)) return *e;
  UnknownStatus(s);
}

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
  p.start = FromName(Field(j, "start").get<std::string>(), kSweepStarts);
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

SweepTally TallySweep(const SweepResult& r) {
  SweepTally t;
  for (const SweepPoint& p : r.points) {
    t.converged += p.converged();
    t.stable += p.stable;
  }
  return t;
}

double ReturnFraction(const BasinResult& r) {
  long returned = 0;
  for (const BasinCell& c : r.cells) returned += c.outcome == BasinOutcome::kReturns;
  const long n = static_cast<long>(r.cells.size());
  return n > 0 ? static_cast<double>(returned) / static_cast<double>(n) : 0.0;
}

Json SweepToJson(const SweepResult& r) {
  Json j;
  j["kind"] = "sweep";
  j["status"] = "complete";
  j["parameters"] = r.parameters;
  Json values = Json::object();
  for (size_t a = 0; a < r.parameters.size(); ++a) values[r.parameters[a]] = r.values[a];
  j["values"] = values;
  const SweepTally tally = TallySweep(r);
  j["points_total"] = r.points.size();
  j["converged"] = tally.converged;
  j["stable"] = tally.stable;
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
  c.outcome = FromName(Field(j, "outcome").get<std::string>(), kBasinOutcomes);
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
  j["return_fraction"] = ReturnFraction(r);
  Json tally = Json::object();
  for (const NamedValue<BasinOutcome>& o : kBasinOutcomes) {
    tally[o.name] = counts[static_cast<int>(o.value)];
  }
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
  for (const NamedValue<OrbitStatus>& s : kOrbitStatuses) {
    tally[s.name] = std::count_if(r.points.begin(), r.points.end(),
                                  [&s](const OrbitDiagramPoint& p) { return p.status == s.value; });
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

}  // namespace hybridgait
