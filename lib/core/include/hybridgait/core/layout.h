// Named layouts of continuous states y, discrete states z, parameters p and excitation parameters s.
//
// A layout is declared once per model, with a name, unit, default and description for every entry.
// Names are resolved to indices once, outside any simulation loop (Remy's note in
// ContStateDefinition: never look names up in the hot path); the hot path works on plain arrays.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace hybridgait {

struct Variable {
  std::string name;
  std::string unit;          // e.g. "rad", "rad/sqrt(l/g)", "kg"; "1" for dimensionless
  double default_value = 0;  // in `unit`
  std::string description;
  // Range of valid values (the model's domain; an optimizer's bounds must lie inside it). An open
  // end excludes the bound itself (a leg length l > 0: lower 0, lower_open).
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_open = false;
  bool upper_open = false;

  // Whether v lies within [lower, upper] (ends open as declared); if not and why != nullptr,
  // *why = "'name' = v is out of range (0, 1]".
  bool InBounds(double v, std::string* why = nullptr) const;
  // The range as text: "(0, 1]", "[0, inf)", "any value".
  std::string RangeText() const;
};

// A variable with a range, for layouts: Bounded({"l_0", "l_0", 1, "leg length"}, 0, kInf, true).
Variable Bounded(Variable v, double lower, double upper, bool lower_open = false,
                 bool upper_open = false);

class Layout {
 public:
  Layout() = default;
  // `kind` names the layout in messages: "continuous state", "discrete state", "parameter".
  // Throws InvalidArgument on an empty or duplicate name.
  Layout(std::string kind, std::vector<Variable> variables);

  int size() const { return static_cast<int>(variables_.size()); }
  bool empty() const { return variables_.empty(); }
  const std::string& kind() const { return kind_; }
  const Variable& operator[](int i) const { return variables_[static_cast<size_t>(i)]; }
  const std::vector<Variable>& variables() const { return variables_; }
  std::vector<std::string> Names() const;
  Eigen::VectorXd Defaults() const;

  // Index of `name`, or nullopt.
  std::optional<int> Find(std::string_view name) const;
  // Index of `name`; throws UnknownName "unknown parameter 'slop' for model M; known: slope, ..."
  // where `owner` is e.g. "model passive_biped".
  int IndexOf(std::string_view name, std::string_view owner = "") const;
  // Indices of several names, in the given order; throws UnknownName as IndexOf, or
  // InvalidArgument on a repeated name.
  std::vector<int> IndicesOf(const std::vector<std::string>& names, std::string_view owner = "") const;

 private:
  std::string kind_;
  std::vector<Variable> variables_;
};

}  // namespace hybridgait
