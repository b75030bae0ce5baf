#include "hybridgait/results/curve_output.h"

#include <cmath>
#include <sstream>

#include "hybridgait/results/branch_output.h"
#include "hybridgait/text/csv.h"

namespace hybridgait {

namespace {

Json Multipliers(const Eigen::VectorXcd& mu) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < mu.size(); ++i) {
    a.push_back({JsonNumber(mu(i).real()), JsonNumber(mu(i).imag())});
  }
  return a;
}

Json Values(const BifurcationCurveResult& c, double p1, double p2) {
  Json v = Json::object();
  v[c.parameter] = JsonNumber(p1);
  v[c.second] = JsonNumber(p2);
  return v;
}

}  // namespace

Json CurveToJson(const HybridModel& model, const Eigen::VectorXd& parameters,
                 const BifurcationCurveResult& c) {
  Json d = Json::object();
  d["model"] = model.name();
  d["type"] = ToString(c.type);
  d["parameter"] = c.parameter;
  d["second"] = c.second;
  d["parameters"] = NamedValues(model.parameters(), parameters);
  Json start = Json::object();
  start["values"] = Values(c, parameters(model.parameters().IndexOf(c.parameter)),
                           c.start.parameter);
  start["state"] = c.start.data.state.size() == model.ny()
                       ? NamedValues(model.continuous_states(), c.start.data.state)
                       : Json(nullptr);
  start["multipliers"] = Multipliers(c.start.multipliers);
  d["start"] = start;
  Json points = Json::array();
  for (const BifurcationCurvePoint& p : c.points) {
    Json q = Json::object();
    q["values"] = Values(c, p.parameter, p.second);
    if (c.type == BifurcationType::kNeimarkSacker) q["kappa"] = JsonNumber(p.kappa);
    q["state"] = NamedNumbers(c.state_names, p.state);
    q["outputs"] = NamedNumbers(c.output_names, p.outputs);
    q["multipliers"] = Multipliers(p.multipliers);
    q["normal_form"] = JsonNumber(p.normal_form);
    q["residual"] = JsonNumber(p.residual_norm);
    q["arclength"] = JsonNumber(p.arclength);
    points.push_back(q);
  }
  d["points"] = points;
  Json codim2 = Json::array();
  for (const CodimTwoPoint& p : c.codim2) {
    Json q = {{"type", p.type},
              {"located", p.located},
              {"values", Values(c, p.parameter, p.second)},
              {"interpolated", Values(c, p.interpolated_parameter, p.interpolated_second)},
              {"index", p.index},
              {"bracket", {JsonNumber(p.parameter_low), JsonNumber(p.parameter_high)}}};
    if (c.type == BifurcationType::kNeimarkSacker) q["kappa"] = JsonNumber(p.kappa);
    q["state"] = p.state.size() == model.ny() ? NamedValues(model.continuous_states(), p.state)
                                              : Json(nullptr);
    q["multipliers"] = Multipliers(p.multipliers);
    q["iterations"] = p.iterations;
    if (!p.located) q["message"] = p.message;
    codim2.push_back(q);
  }
  d["codim2"] = codim2;
  Json counters = {{"points", c.counters.points},
                   {"steps_rejected", c.counters.steps_rejected},
                   {"corrector_iterations", c.counters.corrector_iterations},
                   {"jacobian_evaluations", c.counters.jacobian_evaluations},
                   {"strides", c.counters.problem_work},
                   {"start_branch_strides", c.start_branch_strides}};
  d["counters"] = counters;
  d["status"] = ToString(c.status);
  d["message"] = c.message;
  return d;
}

std::string CurveToCsv(const BifurcationCurveResult& c) {
  std::ostringstream os;
  const bool ns = c.type == BifurcationType::kNeimarkSacker;
  Eigen::Index n_mu = 0;
  for (const BifurcationCurvePoint& p : c.points) n_mu = std::max(n_mu, p.multipliers.size());
  os << "index," << c.parameter << "," << c.second << (ns ? ",kappa" : "");
  for (const std::string& s : c.state_names) os << "," << s;
  for (const std::string& s : c.output_names) os << "," << s;
  for (Eigen::Index i = 0; i < n_mu; ++i) os << ",abs_mu_" << (i + 1);
  os << ",normal_form\n";
  for (size_t k = 0; k < c.points.size(); ++k) {
    const BifurcationCurvePoint& p = c.points[k];
    os << k << "," << FormatCsvCell(p.parameter) << "," << FormatCsvCell(p.second);
    if (ns) os << "," << FormatCsvCell(p.kappa);
    for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(c.state_names.size()); ++i) {
      os << "," << (i < p.state.size() ? FormatCsvCell(p.state(i)) : "");
    }
    for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(c.output_names.size()); ++i) {
      os << "," << (i < p.outputs.size() ? FormatCsvCell(p.outputs(i)) : "");
    }
    for (Eigen::Index i = 0; i < n_mu; ++i) {
      os << "," << (i < p.multipliers.size() ? FormatCsvCell(std::abs(p.multipliers(i))) : "");
    }
    os << "," << FormatCsvCell(p.normal_form) << "\n";
  }
  return os.str();
}

}  // namespace hybridgait
