// JSON of an optimization (hybridgait optimize): the start and final objective, the varied
// parameters, the periodicity residual, the final gait as a find-cycle document, evaluations and
// NLopt's result.
#pragma once

#include "hybridgait/core/model.h"
#include "hybridgait/optimize/optimize.h"
#include "hybridgait/text/json.h"

namespace hybridgait {

// {"model", "status", "objective", "algorithm", "start_objective", "final_objective",
//  "parameters": {name: final value}, "start_parameters": {name: value},
//  "bounds": {name: [lo, hi]}, "periodicity_residual", "cycle" (CycleToJson of the final gait),
//  "evaluations", "rejected", "nlopt_result", "nlopt_result_name", "nlopt_result_meaning",
//  "message"}. Non-finite numbers are null.
Json OptimizeToJson(const HybridModel& model, const OptimizeResult& result);

}  // namespace hybridgait
