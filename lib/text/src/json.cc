#include "hybridgait/text/json.h"

#include <cmath>

#include "hybridgait/core/errors.h"

namespace hybridgait {

Json JsonNumber(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

Json NamedValues(const Layout& layout, const Eigen::Ref<const Eigen::VectorXd>& values) {
  Require(values.size() == layout.size(), "NamedValues: " + std::to_string(values.size()) +
                                              " values for the " + std::to_string(layout.size()) +
                                              " entries of the " + layout.kind() + " layout");
  Json out = Json::object();
  for (int i = 0; i < layout.size(); ++i) {
    out[layout[i].name] = std::isfinite(values[i]) ? Json(values[i]) : Json(nullptr);
  }
  return out;
}

Json NamedNumbers(const std::vector<std::string>& names,
                  const Eigen::Ref<const Eigen::VectorXd>& values) {
  Json out = Json::object();
  for (size_t i = 0; i < names.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    out[names[i]] = k < values.size() ? JsonNumber(values[k]) : Json(nullptr);
  }
  return out;
}

bool AllFinite(const Eigen::Ref<const Eigen::VectorXd>& values) {
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

Json LayoutToJson(const Layout& layout) {
  Json out = Json::array();
  for (const Variable& v : layout.variables()) {
    Json entry;
    entry["name"] = v.name;
    entry["unit"] = v.unit;
    entry["default"] = std::isfinite(v.default_value) ? Json(v.default_value) : Json(nullptr);
    entry["description"] = v.description;
    if (!std::isinf(v.lower) || !std::isinf(v.upper)) entry["range"] = v.RangeText();
    out.push_back(std::move(entry));
  }
  return out;
}

Json ModelToJson(const HybridModel& model) {
  Json out;
  out["name"] = model.name();
  out["description"] = model.description();
  out["continuous_states"] = LayoutToJson(model.continuous_states());
  out["discrete_states"] = LayoutToJson(model.discrete_states());
  out["parameters"] = LayoutToJson(model.parameters());
  Json events = Json::array();
  for (int i = 0; i < model.ne(); ++i) {
    const EventSpec& e = model.events()[static_cast<size_t>(i)];
    Json entry;
    entry["name"] = e.name;
    entry["index"] = i;
    entry["direction"] = ToString(e.direction);
    entry["priority"] = e.priority;
    entry["description"] = e.description;
    events.push_back(std::move(entry));
  }
  out["events"] = std::move(events);
  const SectionSpec& s = model.section();
  out["section"] = {{"free", s.free},
                    {"periodic", s.periodic},
                    {"dependent", s.dependent},
                    {"fixed", s.fixed},
                    {"description", s.description}};
  Json outputs = Json::array();
  for (const OutputSpec& o : model.outputs()) {
    Json entry{{"name", o.name}, {"unit", o.unit}, {"description", o.description}};
    if (o.combine == OutputSpec::Combine::kRatio) {
      entry["ratio"] = {o.numerator, o.denominator};
    }
    outputs.push_back(std::move(entry));
  }
  out["outputs"] = std::move(outputs);
  out["default_state"] = NamedValues(model.continuous_states(), model.DefaultContinuousState());
  out["default_discrete_state"] =
      NamedValues(model.discrete_states(), model.DefaultDiscreteState());
  return out;
}

std::string DumpJson(const Json& document) {
  // error_handler::replace: a stray invalid UTF-8 byte in a user-given name must not throw here.
  return document.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace hybridgait
