// JSON results on nlohmann-json: named values from layouts, model descriptions, printing.
//
// Non-finite numbers are never printed as if they were results: JsonNumber() and NamedValues() turn
// NaN and infinities into null, and the document that carries them must also carry a status that
// says why (for example a simulation that stopped with "non_finite_state").
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <limits>
#include <string>
#include <vector>

#include "hybridgait/core/layout.h"
#include "hybridgait/core/model.h"

namespace hybridgait {

// Every JSON document of hybridgait keeps its keys in insertion order (layout order for states).
using Json = nlohmann::ordered_json;

// A missing value of a result: written as null in JSON, an empty cell in CSV, a gap in a plot.
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// x as a JSON number if finite, null otherwise.
Json JsonNumber(double x);

// {"theta": 0.2, "dtheta": -0.2, ...}: values keyed by the names of `layout`, in layout order
// (Json keeps it). Non-finite entries are null. Throws InvalidArgument if
// values.size() != layout.size().
Json NamedValues(const Layout& layout, const Eigen::Ref<const Eigen::VectorXd>& values);

// {"x": 0.1, "v": null, ...}: values keyed by `names`, in that order. Non-finite entries, and
// names past the end of `values`, are null.
Json NamedNumbers(const std::vector<std::string>& names, const Eigen::Ref<const Eigen::VectorXd>& values);

// True if every entry of `values` is finite.
bool AllFinite(const Eigen::Ref<const Eigen::VectorXd>& values);

// [{"name", "unit", "default", "description"}, ...] for every entry of `layout`.
Json LayoutToJson(const Layout& layout);

// The description of a model, as `hybridgait models --json` prints it:
// {"name", "description", "continuous_states": [...], "discrete_states": [...],
//  "parameters": [...], "events": [{"name", "index", "direction", "priority", "description"}],
//  "section": {"free": [...], "periodic": [...], "dependent": [...], "description"},
//  "default_state": {...}, "default_discrete_state": {...}}
// where the states and parameters are LayoutToJson() arrays and default_state is the model's
// DefaultContinuousState() (which may differ from the layout defaults).
Json ModelToJson(const HybridModel& model);

// The document as printed on stdout: indented by 2, numbers in shortest round-trip form, one
// trailing newline.
std::string DumpJson(const Json& document);

}  // namespace hybridgait
