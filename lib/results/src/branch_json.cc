// The `continue` JSON document of a branch (the resume format): writing and reading it back.
#include <cerrno>
#include <cmath>
#include <system_error>
#include <fstream>
#include <limits>
#include <sstream>

#include "hybridgait/core/errors.h"
#include "hybridgait/results/branch_output.h"
#include "hybridgait/text/atomic_file.h"

namespace hybridgait {

// nlohmann-json conversions of the document's parts that need no names from the branch (found by
// argument-dependent lookup from Json's get<T>() and assignment).
void to_json(Json& j, const ContinuationCounters& c) {
  j = {{"points", c.points},
       {"steps_rejected", c.steps_rejected},
       {"corrector_iterations", c.corrector_iterations},
       {"residual_evaluations", c.residual_evaluations},
       {"jacobian_evaluations", c.jacobian_evaluations},
       {"location_corrections", c.location_corrections},
       {"strides", c.problem_work}};
}

// Counters are informative: a missing or non-integer one reads as its default.
void from_json(const Json& j, ContinuationCounters& c) {
  const auto get = [&j](const char* key, long fallback) {
    return j.contains(key) && j[key].is_number_integer() ? j[key].get<long>() : fallback;
  };
  c.points = get("points", 0);
  c.steps_rejected = get("steps_rejected", 0);
  c.corrector_iterations = get("corrector_iterations", 0);
  c.residual_evaluations = get("residual_evaluations", 0);
  c.jacobian_evaluations = get("jacobian_evaluations", 0);
  c.location_corrections = get("location_corrections", 0);
  c.problem_work = get("strides", -1);
}

void to_json(Json& j, BifurcationType t) { j = ToString(t); }
// Throws InvalidArgument naming the valid types.
void from_json(const Json& j, BifurcationType& t) { t = BifurcationTypeFromString(j.get<std::string>()); }

namespace {

// Json is ordered (text/json.h), so states keep their layout order in the file and after reading it
// back.

Json Multipliers(const Eigen::VectorXcd& mu) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < mu.size(); ++i) a.push_back({mu(i).real(), mu(i).imag()});
  return a;
}

Json Vector(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(JsonNumber(v(i)));
  return a;
}

// "outputs": {name: value} in the branch's output order, then "stride_time" and "speed" as keys
// of their own (null where the branch has no such output), as the find-cycle document has them.
void AddOutputs(const Branch& b, const PointData& d, Json* q) {
  (*q)["outputs"] = NamedNumbers(b.output_names, d.outputs);
  for (const char* key : {"stride_time", "speed"}) {
    const int i = b.OutputIndex(key);
    (*q)[key] = i >= 0 && i < d.outputs.size() ? JsonNumber(d.outputs(i)) : Json(nullptr);
  }
}

[[noreturn]] void Malformed(const std::string& source, const std::string& what) {
  throw InvalidArgument(source + ": " + what +
                        "; expected a continuation branch document (BranchToJson)");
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
  for (const auto& [name, value] : doc.parameters) params[name] = JsonNumber(value);
  j["parameters"] = params;
  j["unknowns"] = b.unknown_names;
  j["outputs"] = b.output_names;
  j["parameter_weight"] = b.parameter_weight;
  Json points = Json::array();
  for (const BranchPoint& p : b.points) {
    Json q;
    q["value"] = p.parameter;
    q["state"] = NamedNumbers(b.state_names, p.data.state);
    q["unknowns"] = NamedNumbers(b.unknown_names, p.x);
    AddOutputs(b, p.data, &q);
    q["multipliers"] = Multipliers(p.multipliers);
    q["max_abs_multiplier"] = JsonNumber(p.MaxAbsMultiplier());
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
    q["type"] = f.type;
    q["value"] = f.parameter;
    q["index"] = f.index;
    q["located"] = f.located;
    q["value_low"] = f.parameter_low;
    q["value_high"] = f.parameter_high;
    q["arclength"] = f.arclength;
    q["unknowns"] = NamedNumbers(b.unknown_names, f.x);
    q["state"] = NamedNumbers(b.state_names, f.data.state);
    AddOutputs(b, f.data, &q);
    q["multipliers"] = Multipliers(f.multipliers);
    bifs.push_back(std::move(q));
  }
  j["bifurcations"] = std::move(bifs);
  j["counters"] = doc.counters;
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
  // Output names from the top-level list; a document written before there was one has the two
  // outputs stride_time and speed as keys of its points (null where not defined).
  const bool legacy_outputs = !j.contains("outputs");
  if (!legacy_outputs) {
    const Json& u = j["outputs"];
    if (!u.is_array()) Malformed(source, "field 'outputs' is not an array of names");
    for (const Json& name : u) {
      if (!name.is_string()) Malformed(source, "field 'outputs' is not an array of names");
      b.output_names.push_back(name.get<std::string>());
    }
  } else if (!points.empty()) {
    for (const char* key : {"stride_time", "speed"}) {
      if (points[0].is_object() && points[0].contains(key)) b.output_names.emplace_back(key);
    }
  }
  // A point's (or bifurcation's) outputs: from its "outputs" object, or the legacy keys.
  auto read_outputs = [&](const Json& q, const std::string& where) -> Eigen::VectorXd {
    if (legacy_outputs) {
      Eigen::VectorXd v(static_cast<Eigen::Index>(b.output_names.size()));
      for (size_t i = 0; i < b.output_names.size(); ++i) {
        v(static_cast<Eigen::Index>(i)) =
            OptionalNumber(q, b.output_names[i].c_str(), kNaN, source, where);
      }
      return v;
    }
    if (!q.contains("outputs")) {
      return Eigen::VectorXd::Constant(static_cast<Eigen::Index>(b.output_names.size()), kNaN);
    }
    return ReadNamed(q["outputs"], b.output_names, source, where + "outputs.");
  };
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
    p.data.outputs = read_outputs(q, where);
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
        f.type = type.get<BifurcationType>();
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
      f.data.outputs = read_outputs(q, where);
      if (q.contains("multipliers")) {
        f.multipliers = ReadMultipliers(q["multipliers"], source, where + "multipliers");
      }
      b.bifurcations.push_back(std::move(f));
    }
  }
  if (j.contains("counters") && j["counters"].is_object()) {
    doc.counters = j["counters"].get<ContinuationCounters>();
  }
  return doc;
}

void WriteBranchJson(const std::string& path, const BranchDocument& doc) {
  WriteFileAtomically(path, BranchToJson(doc));
}

BranchDocument ReadBranchJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InvalidArgument("cannot read branch file '" + path + "': " +
                          std::generic_category().message(errno) +
                          "; give a file written by WriteBranchJson");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return BranchFromJson(ss.str(), "'" + path + "'");
}

}  // namespace hybridgait
