#include "hybridgait/jobs/model_inputs.h"

#include <cstdlib>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/log.h"
#include "hybridgait/sim/simulator_options.h"
#include "hybridgait/text/assignments.h"

namespace hybridgait {

std::map<std::string, double> NamedParameters(const HybridModel& m, const Eigen::VectorXd& p) {
  std::map<std::string, double> named;
  for (int i = 0; i < m.np(); ++i) named[m.parameters()[i].name] = p(i);
  return named;
}

ModelInputs ResolveModelInputs(const ModelInputOptions& options, const ModelRegistry& models) {
  ModelInputs in;
  in.model = models.Create(options.model);
  const HybridModel& m = *in.model;
  const std::string owner = "model " + m.name();
  in.p = m.DefaultParameters();
  const auto both = [](const std::vector<std::string>& texts, std::string_view flag,
                       const std::vector<std::pair<std::string, double>>& values) {
    std::vector<Assignment> all;
    for (const std::string& text : texts) all.push_back(ParseAssignment(text, flag));
    for (const auto& [name, value] : values) all.push_back({name, value, ""});
    return all;
  };
  ApplyParsedAssignments(both(options.set, "--set", options.set_values), "--set", owner,
                         {{&m.parameters(), &in.p}});
  m.CheckParameters(in.p.data());

  in.y0 = m.DefaultContinuousState();
  in.z0 = m.DefaultDiscreteState();
  Require(in.y0.size() == m.ny() && in.z0.size() == m.nz(),
          "model " + m.name() + " has a default state of the wrong size (a bug in the model)");
  in.initialized =
      ApplyParsedAssignments(both(options.init, "--init", options.init_values), "--init", owner,
                             {{&m.continuous_states(), &in.y0}, {&m.discrete_states(), &in.z0}});
  // A discrete state outside its declared range (a phase 3 of a model with phases 1 and 2) is no
  // mode of the model; simulated, it would fail or mean nothing.
  for (int i = 0; i < m.nz(); ++i) {
    const Variable& v = m.discrete_states()[i];
    std::string why;
    Require(v.InBounds(in.z0(i), &why), [&] {
      return "discrete state " + why + " for " + owner + "; set e.g. --init " + v.name + "=" +
             NumberForMessage(v.default_value, 10) + " (the default)";
    });
  }
  bool any_continuous = false;
  bool any_dependent = false;
  for (const std::string& name : in.initialized) {
    if (m.continuous_states().Find(name)) any_continuous = true;
    for (const std::string& d : m.section().dependent) any_dependent |= (d == name);
  }
  if (any_continuous && !any_dependent && !options.raw_init && !m.section().dependent.empty()) {
    m.CompleteSection(in.y0.data(), in.z0.data(), in.p.data(), in.y0.data());
    Logger().debug("completed the section's dependent coordinates ({}) from --init",
                   JoinNames(m.section().dependent));
  }
  return in;
}

SimulatorOptions ResolveIntegratorFlags(const IntegratorFlags& flags,
                                        const SimulatorOptions& base) {
  SimulatorOptions o = base;
  // Range checks by the option schema first, so that the message names the flag rather than the
  // SimulatorOptions field.
  o.rtol = OptionValue(option::kRtol, flags.rtol, o.rtol, flags.places);
  o.atol = OptionValue(option::kAtol, flags.atol, o.atol, flags.places);
  o.t_max = OptionValue(option::kTMax, flags.t_max, o.t_max, flags.places);
  if (flags.method) o.method = *flags.method;
  std::string why;
  Require(o.IsValid(&why), "invalid integrator options: " + why);
  return o;
}

namespace {
// A typed value as the user would have written it: the fewest significant digits that read back
// as the same double ("1e-20", not "9.9999999999999995e-21").
std::string ShortestNumber(double x) {
  for (int digits = 1; digits < 17; ++digits) {
    const std::string text = NumberForMessage(x, digits);
    if (std::strtod(text.c_str(), nullptr) == x) return text;
  }
  return NumberForMessage(x, 17);
}
}  // namespace

// A typed value out of range is judged as the command line judges its text (ParseOption), so
// that the message is the same however the value was given.
double OptionValue(const OptionSpec& spec, const std::optional<double>& value, double fallback) {
  if (!value) return fallback;
  if (spec.Accepts(*value)) return *value;
  const std::string text = ShortestNumber(*value);
  ParseOption(spec, text);  // throws
  return CheckOption(spec, *value, text, spec.Flag());
}

long OptionValue(const OptionSpec& spec, const std::optional<long>& value, long fallback) {
  if (!value) return fallback;
  const auto x = static_cast<double>(*value);
  if (spec.Accepts(x)) return *value;
  const std::string text = std::to_string(*value);
  ParseOption(spec, text);  // throws
  return static_cast<long>(CheckOption(spec, x, text, spec.Flag()));
}

void OptionPlaces::Set(const std::string& key, const std::string& place) {
  for (auto& [k, p] : places) {
    if (k == key) {
      p = place;
      return;
    }
  }
  places.emplace_back(key, place);
}

const std::string* OptionPlaces::Find(const char* key) const {
  for (const auto& [k, p] : places) {
    if (k == key) return &p;
  }
  return nullptr;
}

void OptionPlaces::SetText(const std::string& key, const std::string& text) {
  for (auto& [k, t] : texts) {
    if (k == key) {
      t = text;
      return;
    }
  }
  texts.emplace_back(key, text);
}

const std::string* OptionPlaces::Text(const char* key) const {
  for (const auto& [k, t] : texts) {
    if (k == key) return &t;
  }
  return nullptr;
}

namespace {

// A value out of range, worded as the study reader words it: "PLACE: RANGE, got X; write e.g.
// KEY = EXAMPLE".
[[noreturn]] void FailAt(const OptionSpec& spec, const std::string& place, const std::string& text) {
  throw PlacedInvalidArgument(place + ": " + spec.RangeText() + ", got " + text + "; write e.g. " +
                              spec.key + " = " + spec.example);
}

// A value given on the command line is judged on the text it was typed as (ParseOption's range
// message, "invalid value 'TEXT' for FLAG: ..."), so that the message repeats what the user wrote.
void CheckGivenText(const OptionSpec& spec, bool given, const OptionPlaces& places) {
  if (const std::string* text = given ? places.Text(spec.key) : nullptr) ParseOption(spec, *text);
}

}  // namespace

double OptionValue(const OptionSpec& spec, const std::optional<double>& value, double fallback,
                   const OptionPlaces& places) {
  const std::string* place = value ? places.Find(spec.key) : nullptr;
  if (place == nullptr) {
    CheckGivenText(spec, value.has_value(), places);
    return OptionValue(spec, value, fallback);
  }
  if (!spec.Accepts(*value)) FailAt(spec, *place, NumberForMessage(*value));
  return *value;
}

long OptionValue(const OptionSpec& spec, const std::optional<long>& value, long fallback,
                 const OptionPlaces& places) {
  const std::string* place = value ? places.Find(spec.key) : nullptr;
  if (place == nullptr) {
    CheckGivenText(spec, value.has_value(), places);
    return OptionValue(spec, value, fallback);
  }
  if (!spec.Accepts(static_cast<double>(*value))) FailAt(spec, *place, std::to_string(*value));
  return *value;
}

}  // namespace hybridgait
