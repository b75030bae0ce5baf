#include "hybridgait/core/model.h"

#include <algorithm>
#include <cmath>

#include "hybridgait/core/errors.h"

namespace hybridgait {

const char* ToString(Direction d) { return kDirections.Name(d); }

HybridModel::HybridModel(std::string name, std::string description, Layout y, Layout z, Layout p,
                         std::vector<EventSpec> events, SectionSpec section,
                         std::vector<OutputSpec> outputs)
    : name_(std::move(name)),
      description_(std::move(description)),
      y_layout_(std::move(y)),
      z_layout_(std::move(z)),
      p_layout_(std::move(p)),
      events_(std::move(events)),
      section_(std::move(section)) {
  const std::string owner = "model " + name_;
  // Section names must be real states: resolve them once, here, so a typo fails at construction.
  y_layout_.IndicesOf(section_.free, owner);
  y_layout_.IndicesOf(section_.periodic, owner);
  y_layout_.IndicesOf(section_.dependent, owner);
  for (const std::string& f : section_.fixed) {
    y_layout_.IndexOf(f, owner);
    for (const auto* list : {&section_.free, &section_.periodic, &section_.dependent}) {
      for (const std::string& n : *list) {
        Require(n != f, owner + ": state '" + f +
                            "' is a fixed state of the section and cannot also be free, periodic "
                            "or dependent");
      }
    }
  }
  outputs_.push_back({"stride_time", "model time",
                      "duration of the strides of one application of the stride map",
                      OutputSpec::Combine::kSum, "", ""});
  for (OutputSpec& o : outputs) outputs_.push_back(std::move(o));
  for (size_t i = 0; i < outputs_.size(); ++i) {
    const OutputSpec& o = outputs_[i];
    Require(!o.name.empty(), owner + ": output #" + std::to_string(i) + " has no name");
    for (size_t j = 0; j < i; ++j) {
      Require(outputs_[j].name != o.name,
              owner + ": output name '" + o.name + "' is declared twice");
    }
    if (o.combine == OutputSpec::Combine::kRatio) {
      for (const std::string* part : {&o.numerator, &o.denominator}) {
        bool found = false;
        for (const OutputSpec& q : outputs_) {
          found = found || (q.name == *part && q.combine == OutputSpec::Combine::kSum);
        }
        Require(found, owner + ": ratio output '" + o.name + "' names '" + *part +
                           "', which is not a summed output declared before it");
      }
    }
  }
  for (size_t i = 0; i < events_.size(); ++i) {
    Require(!events_[i].name.empty(), owner + ": event #" + std::to_string(i) + " has no name");
    for (size_t j = 0; j < i; ++j) {
      Require(events_[j].name != events_[i].name,
              owner + ": event name '" + events_[i].name + "' is declared twice");
    }
  }
}

int HybridModel::EventIndex(const std::string& name) const {
  std::vector<std::string> names;
  for (int i = 0; i < ne(); ++i) {
    if (events_[static_cast<size_t>(i)].name == name) return i;
    names.push_back(events_[static_cast<size_t>(i)].name);
  }
  throw UnknownName("unknown event '" + name + "' for model " + name_ + "; known: " +
                    JoinNames(names));
}

std::vector<OutputSpec> WalkerOutputs(const std::string& length_unit,
                                      const std::string& speed_unit) {
  using C = OutputSpec::Combine;
  return {{"step_length", length_unit, "distance travelled along the ground in the stride",
           C::kSum, "", ""},
          {"speed", speed_unit, "step_length / stride_time", C::kRatio, "step_length",
           "stride_time"}};
}

int HybridModel::OutputIndex(const std::string& name) const {
  // The list of names only for the message: stride maps look outputs up for every stride.
  for (int i = 0; i < num_outputs(); ++i) {
    if (outputs_[static_cast<size_t>(i)].name == name) return i;
  }
  std::vector<std::string> names;
  for (const OutputSpec& o : outputs_) names.push_back(o.name);
  throw UnknownName("unknown stride output '" + name + "' of model " + name_ + "; known: " +
                    JoinNames(names));
}

bool HybridModel::HasOutput(const std::string& name) const {
  return std::any_of(outputs_.begin(), outputs_.end(),
                     [&name](const OutputSpec& o) { return o.name == name; });
}

void HybridModel::CheckParameters(const double* p) const {
  for (int i = 0; i < np(); ++i) {
    if (!std::isfinite(p[i])) {
      throw InvalidArgument("parameter '" + p_layout_[i].name + "' of model " + name_ +
                            " is not finite; give it a finite value");
    }
    std::string why;
    if (!p_layout_[i].InBounds(p[i], &why)) {
      const Variable& v = p_layout_[i];
      throw InvalidArgument("parameter " + why + " for model " + name_ + "; set e.g. " + v.name +
                            "=" + NumberForMessage(v.default_value, 10) + " (the default)");
    }
  }
}

}  // namespace hybridgait
