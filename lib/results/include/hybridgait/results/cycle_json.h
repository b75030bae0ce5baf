// Limit cycles (hybridgait/cycles/cycle.h) as JSON: the `hybridgait find-cycle --json` contract in
// the README.
#pragma once

#include "hybridgait/core/model.h"
#include "hybridgait/cycles/cycle.h"
#include "hybridgait/cycles/floquet.h"
#include "hybridgait/text/json.h"

namespace hybridgait {

// {"method", "status", "multipliers": [[re, im], ...], "kinds": ["non_trivial", ...], "max_abs",
//  "stable", "message"}: all ny multipliers, non-trivial first (FloquetResult order); a
// non-finite number is null.
Json FloquetToJson(const FloquetResult& floquet);

// {"model", "parameters", "converged", "status", "residual", "iterations", "unknowns", "state",
//  "discrete_state", "stride_time", "speed", "outputs": {name: value}, "floquet", "events": [{"name", "index", "time"}],
//  "strides_simulated", "message"}. "floquet" is null when it was not computed (not converged, or
// not asked for). States and parameters are keyed by name; non-finite numbers are null.
Json CycleToJson(const HybridModel& model, const CycleResult& cycle);

// The stride outputs keyed by name (HybridModel::outputs() order); {} if the sizes differ.
Json OutputsToJson(const HybridModel& model, const Eigen::VectorXd& outputs);

}  // namespace hybridgait
