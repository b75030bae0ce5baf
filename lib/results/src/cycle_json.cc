#include "hybridgait/results/cycle_json.h"

#include "event_json.h"

namespace hybridgait {

Json FloquetToJson(const FloquetResult& f) {
  Json out;
  out["method"] = ToString(f.method);
  out["flow_multiplier"] = ToString(f.flow_multiplier);
  out["status"] = ToString(f.status);
  Json multipliers = Json::array();
  Json kinds = Json::array();
  for (const FloquetMultiplier& m : f.multipliers) {
    multipliers.push_back(Json::array({JsonNumber(m.value.real()), JsonNumber(m.value.imag())}));
    kinds.push_back(ToString(m.kind));
  }
  out["multipliers"] = std::move(multipliers);
  out["kinds"] = std::move(kinds);
  out["max_abs"] = JsonNumber(f.max_abs);
  out["stable"] = f.ok() && f.stable;
  out["message"] = f.message;
  return out;
}

Json OutputsToJson(const HybridModel& model, const Eigen::VectorXd& outputs) {
  Json out = Json::object();
  if (outputs.size() != model.num_outputs()) return out;
  for (int i = 0; i < model.num_outputs(); ++i) {
    out[model.outputs()[static_cast<size_t>(i)].name] = JsonNumber(outputs[i]);
  }
  return out;
}

Json CycleToJson(const HybridModel& model, const CycleResult& c) {
  Json out;
  out["model"] = model.name();
  out["parameters"] = c.parameters.size() == model.np()
                          ? NamedValues(model.parameters(), c.parameters)
                          : Json(nullptr);
  out["converged"] = c.converged();
  out["status"] = ToString(c.status);
  out["residual"] = JsonNumber(c.residual);
  out["iterations"] = c.iterations;
  out["shooting"] = ToString(c.options.shooting);
  out["segments"] = c.segments;
  Json unknowns = Json::object();
  for (size_t i = 0; i < c.unknown_names.size() && static_cast<Eigen::Index>(i) < c.unknowns.size();
       ++i) {
    unknowns[c.unknown_names[i]] = JsonNumber(c.unknowns[static_cast<Eigen::Index>(i)]);
  }
  out["unknowns"] = std::move(unknowns);
  out["state"] = c.state.size() == model.ny() ? NamedValues(model.continuous_states(), c.state)
                                              : Json(nullptr);
  out["discrete_state"] = c.discrete_state.size() == model.nz()
                              ? NamedValues(model.discrete_states(), c.discrete_state)
                              : Json(nullptr);
  out["stride_time"] = JsonNumber(c.stride_time);
  out["speed"] = c.speed ? JsonNumber(*c.speed) : Json(nullptr);
  out["outputs"] = OutputsToJson(model, c.outputs);
  out["floquet"] = c.floquet_computed ? FloquetToJson(c.floquet) : Json(nullptr);
  Json events = Json::array();
  for (int k = 0; k < c.events.size(); ++k) {
    events.push_back(EventToJson(model, c.events[k]));
  }
  out["events"] = std::move(events);
  out["strides_simulated"] = c.strides_simulated;
  out["message"] = c.message;
  return out;
}

}  // namespace hybridgait
