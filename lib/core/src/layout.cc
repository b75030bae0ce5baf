#include "hybridgait/core/layout.h"

#include <algorithm>
#include <cmath>

#include "hybridgait/core/errors.h"

namespace hybridgait {

bool Variable::InBounds(double v, std::string* why) const {
  const bool ok = (lower_open ? v > lower : v >= lower) && (upper_open ? v < upper : v <= upper);
  if (!ok && why) {
    *why = "'" + name + "' = " + NumberForMessage(v, 10) + " is out of range " + RangeText();
  }
  return ok;
}

std::string Variable::RangeText() const {
  if (std::isinf(lower) && std::isinf(upper)) return "any value";
  auto end = [](double b) {
    return std::isinf(b) ? std::string(b < 0 ? "-inf" : "inf") : NumberForMessage(b, 10);
  };
  return std::string(lower_open || std::isinf(lower) ? "(" : "[") + end(lower) + ", " +
         end(upper) + (upper_open || std::isinf(upper) ? ")" : "]");
}

Variable Bounded(Variable v, double lower, double upper, bool lower_open, bool upper_open) {
  v.lower = lower;
  v.upper = upper;
  v.lower_open = lower_open;
  v.upper_open = upper_open;
  return v;
}

Layout::Layout(std::string kind, std::vector<Variable> variables)
    : kind_(std::move(kind)), variables_(std::move(variables)) {
  // The messages are built only on failure: building them eagerly in the quadratic duplicate
  // check made the 100-parameter quadruped's layout cost about a millisecond at every start.
  for (size_t i = 0; i < variables_.size(); ++i) {
    if (variables_[i].name.empty()) {
      throw InvalidArgument("Layout: " + kind_ + " #" + std::to_string(i) +
                  " has an empty name; give every entry a name");
    }
    for (size_t j = 0; j < i; ++j) {
      if (variables_[j].name == variables_[i].name) {
        throw InvalidArgument("Layout: " + kind_ + " name '" + variables_[i].name +
                              "' is declared twice");
      }
    }
  }
}

std::vector<std::string> Layout::Names() const {
  std::vector<std::string> names;
  names.reserve(variables_.size());
  for (const Variable& v : variables_) names.push_back(v.name);
  return names;
}

Eigen::VectorXd Layout::Defaults() const {
  Eigen::VectorXd d(size());
  for (int i = 0; i < size(); ++i) d[i] = (*this)[i].default_value;
  return d;
}

std::optional<int> Layout::Find(std::string_view name) const {
  for (int i = 0; i < size(); ++i) {
    if ((*this)[i].name == name) return i;
  }
  return std::nullopt;
}

int Layout::IndexOf(std::string_view name, std::string_view owner) const {
  if (const auto i = Find(name)) return *i;
  std::string message = "unknown " + kind_ + " '" + std::string(name) + "'";
  if (!owner.empty()) message += " for " + std::string(owner);
  message += empty() ? std::string("; it has none") : "; known: " + JoinNames(Names());
  throw UnknownName(message);
}

std::vector<int> Layout::IndicesOf(const std::vector<std::string>& names,
                                   std::string_view owner) const {
  std::vector<int> indices;
  indices.reserve(names.size());
  for (const std::string& name : names) {
    const int i = IndexOf(name, owner);
    Require(std::find(indices.begin(), indices.end(), i) == indices.end(),
            kind_ + " '" + name + "' is named twice; name each one once");
    indices.push_back(i);
  }
  return indices;
}

}  // namespace hybridgait
