#include "hybridgait/core/model.h"

#include <cmath>

#include "hybridgait/core/errors.h"

namespace hybridgait {

const char* ToString(Direction d) {
  switch (d) {
    case Direction::kFalling:
      return "falling";
    case Direction::kEither:
      return "either";
    case Direction::kRising:
      return "rising";
  }
  return "unknown";
}

HybridModel::HybridModel(std::string name, std::string description, Layout y, Layout z, Layout p,
                         std::vector<EventSpec> events, SectionSpec section)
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

void HybridModel::CheckParameters(const double* p) const {
  for (int i = 0; i < np(); ++i) {
    if (!std::isfinite(p[i])) {
      throw InvalidArgument("parameter '" + p_layout_[i].name + "' of model " + name_ +
                            " is not finite; give it a finite value");
    }
  }
}

}  // namespace hybridgait
