#include "hybridgait/results/optimize_json.h"

#include "hybridgait/results/cycle_json.h"

namespace hybridgait {

namespace {

// {event, time, rate} of a crossing, or null where there is none.
Json CrossingToJson(const HybridModel& model, const EventCrossing& c) {
  if (c.index < 0) return Json(nullptr);
  return {{"event", model.events()[static_cast<size_t>(c.event)].name},
          {"time", JsonNumber(c.time)},
          {"rate", JsonNumber(c.rate)}};
}

}  // namespace

Json OptimizeToJson(const HybridModel& model, const OptimizeResult& r) {
  Json out;
  out["model"] = model.name();
  out["status"] = ToString(r.status);
  out["objective"] = r.objective;
  out["algorithm"] = ToString(r.options.algorithm);
  out["periodicity"] = ToString(r.options.formulation());
  out["max_multiplier"] =
      r.options.max_multiplier ? JsonNumber(*r.options.max_multiplier) : Json(nullptr);
  out["start_objective"] = JsonNumber(r.start_objective);
  out["final_objective"] = JsonNumber(r.final_objective);
  Json final_values = Json::object(), start_values = Json::object(), bounds = Json::object();
  for (size_t i = 0; i < r.varied.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    if (k < r.final_values.size()) final_values[r.varied[i]] = JsonNumber(r.final_values[k]);
    if (k < r.start_values.size()) start_values[r.varied[i]] = JsonNumber(r.start_values[k]);
  }
  for (const ParameterBounds& b : r.bounds) {
    bounds[b.name] = Json::array({JsonNumber(b.lower), JsonNumber(b.upper)});
  }
  out["parameters"] = std::move(final_values);
  out["start_parameters"] = std::move(start_values);
  out["bounds"] = std::move(bounds);
  out["periodicity_residual"] = JsonNumber(r.periodicity_residual);
  out["start_max_abs_multiplier"] = JsonNumber(r.start_max_abs_multiplier);
  out["start_stability_measure"] = JsonNumber(r.start_stability_measure);
  out["final_max_abs_multiplier"] = JsonNumber(r.final_max_abs_multiplier);
  out["final_stability_measure"] = JsonNumber(r.final_stability_measure);
  out["start_event_crossing"] = CrossingToJson(model, r.start_crossing);
  out["final_event_crossing"] = CrossingToJson(model, r.final_crossing);
  out["cycle"] = r.cycle.state.size() == model.ny() ? CycleToJson(model, r.cycle) : Json(nullptr);
  out["evaluations"] = r.evaluations;
  out["rejected"] = r.rejected;
  out["nlopt_result"] = r.nlopt_result;
  out["nlopt_result_name"] = r.nlopt_result_name;
  out["nlopt_result_meaning"] = r.nlopt_result_meaning;
  if (r.gradient_check.computed) {
    const GradientCheck& g = r.gradient_check;
    out["gradient_check"] = {{"entries", g.entries},       {"function", g.function},
                             {"variable", g.variable},     {"exact", JsonNumber(g.exact)},
                             {"central", JsonNumber(g.central)}, {"error", JsonNumber(g.error)},
                             {"step", JsonNumber(g.step)}};
  }
  Json starts = Json::array();
  for (const StartOutcome& s : r.starts) {
    Json start_p = Json::object(), final_p = Json::object();
    for (size_t i = 0; i < r.varied.size(); ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      if (k < s.start_values.size()) start_p[r.varied[i]] = JsonNumber(s.start_values[k]);
      if (k < s.final_values.size()) final_p[r.varied[i]] = JsonNumber(s.final_values[k]);
    }
    starts.push_back({{"status", ToString(s.status)},
                      {"start_parameters", std::move(start_p)},
                      {"parameters", std::move(final_p)},
                      {"start_objective", JsonNumber(s.start_objective)},
                      {"final_objective", JsonNumber(s.final_objective)},
                      {"periodicity_residual", JsonNumber(s.periodicity_residual)},
                      {"final_max_abs_multiplier", JsonNumber(s.final_max_abs_multiplier)},
                      {"evaluations", s.evaluations},
                      {"message", s.message}});
  }
  out["starts"] = std::move(starts);
  out["best_start"] = r.best_start;
  out["message"] = r.message;
  return out;
}

}  // namespace hybridgait
