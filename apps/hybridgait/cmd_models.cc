// hybridgait models [NAME...] [--json]: the models (built in and from plugins) with their states,
// parameters (defaults, units, descriptions), events and Poincare section; a plugin's model also
// says which plugin it came from.
#include <cmath>
#include <iostream>

#include "builtin_models.h"
#include "common.h"
#include "hybridgait/core/errors.h"
#include "hybridgait/text/json.h"

namespace hybridgait::cli::cmd_models {
namespace {

struct Options {
  std::vector<std::string> names;  // empty: all
  bool json = false;
};

std::string Join(const std::vector<std::string>& names) {
  return names.empty() ? std::string("none") : JoinNames(names);
}

void PrintLayout(const Layout& layout, const std::string& title) {
  std::cout << "  " << title << ":";
  if (layout.empty()) {
    std::cout << " none\n";
    return;
  }
  std::cout << "\n";
  std::vector<std::vector<std::string>> rows;
  for (const Variable& v : layout.variables()) {
    const bool bounded = !std::isinf(v.lower) || !std::isinf(v.upper);
    rows.push_back({v.name, "[" + v.unit + "]", FormatNumber(v.default_value),
                    v.description + (bounded ? "; range " + v.RangeText() : "")});
  }
  std::cout << FormatTable(rows, 4);
}

void PrintModel(const HybridModel& m, const std::string& origin) {
  std::cout << m.name() << ": " << m.description() << "\n";
  if (!origin.empty()) std::cout << "  from " << origin << "\n";
  PrintLayout(m.continuous_states(), "continuous states (name, unit, default, description)");
  PrintLayout(m.discrete_states(), "discrete states");
  PrintLayout(m.parameters(), "parameters");
  std::cout << "  events:";
  if (m.ne() == 0) std::cout << " none";
  std::cout << "\n";
  std::vector<std::vector<std::string>> rows;
  for (int i = 0; i < m.ne(); ++i) {
    const EventSpec& e = m.events()[static_cast<size_t>(i)];
    rows.push_back({std::to_string(i), e.name, ToString(e.direction),
                    "priority " + std::to_string(e.priority), e.description});
  }
  std::cout << FormatTable(rows, 4);
  const SectionSpec& s = m.section();
  std::cout << "  section: " << (s.description.empty() ? "-" : s.description) << "\n";
  std::cout << "    free: " << Join(s.free) << "; periodic: " << Join(s.periodic)
            << "; dependent: " << Join(s.dependent)
            << (s.fixed.empty() ? "" : "; fixed: " + Join(s.fixed)) << "\n";
  std::cout << "  stride outputs:";
  for (const OutputSpec& out : m.outputs()) {
    std::cout << " " << out.name << " [" << out.unit << "]";
  }
  std::cout << "\n";
  std::cout << "  default state: "
            << FormatNamedValues(m.continuous_states(), m.DefaultContinuousState()) << "\n";
}

int Run(const Options& o, const RunControl& control) {
  const ModelRegistry& registry = Models();
  const std::vector<std::string> names = o.names.empty() ? registry.Names() : o.names;
  std::vector<std::unique_ptr<HybridModel>> models;
  for (const std::string& name : names) models.push_back(registry.Create(name));  // may throw
  if (control.check_only) return kExitSuccess;

  if (o.json) {
    Json list = Json::array();
    for (size_t i = 0; i < models.size(); ++i) {
      list.push_back(ModelToJson(*models[i]));
      const std::string origin = registry.Origin(names[i]);
      if (!origin.empty()) list.back()["origin"] = origin;  // "plugin 'FILE'"
    }
    PrintJson(Json{{"models", std::move(list)}});
    return kExitSuccess;
  }
  if (models.empty()) std::cout << "no models are registered\n";
  for (size_t i = 0; i < models.size(); ++i) {
    if (i > 0) std::cout << "\n";
    PrintModel(*models[i], registry.Origin(names[i]));
  }
  return kExitSuccess;
}

}  // namespace

void Register(CLI::App& parent, CommandList& commands) {
  const auto [app, o] = commands.Add(parent, "models",
                                     "List the models (built in and from plugins): states, "
                                     "parameters, events, section",
                                     Run);
  app->add_option("NAME", o->names, "Only these models (default: all)");
  AddJsonFlag(app, &o->json);
}

}  // namespace hybridgait::cli::cmd_models
