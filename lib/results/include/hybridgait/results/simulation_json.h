// Results of hybridgait::Simulator as JSON (the `hybridgait simulate --json` contract in the README)
// and its dense samples as CSV.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "hybridgait/core/model.h"
#include "hybridgait/sim/simulator.h"
#include "hybridgait/text/json.h"

namespace hybridgait {

// The simulate document:
// {"model", "parameters", "initial_state", "initial_discrete_state", "status", "strides",
//  "strides_requested", "t_final",
//  "events": [{"name", "index", "time", "stride", "simultaneous", "ends_stride",
//              "y_minus", "y_plus", "z_minus", "z_plus"}],
//  "final_state", "final_discrete_state",
//  "counters": {"steps", "rhs_evals", "root_evals", "events", "restarts"},
//  "options": {"rtol", "atol", "t_max", "max_events", "output_interval"}, "message"}
// "index" is the event's index in the model's event list (as `hybridgait models` lists them),
// "strides" the number of strides completed. States are keyed by name; non-finite values are null
// (then "status" says why, e.g. "non_finite_state").
Json SimulationToJson(const HybridModel& model, const Eigen::Ref<const Eigen::VectorXd>& p,
                      const Eigen::Ref<const Eigen::VectorXd>& y0,
                      const Eigen::Ref<const Eigen::VectorXd>& z0, int strides_requested,
                      const SimulationResult& result);

// Column names of the samples CSV: "t", then the continuous and the discrete state names.
// Throws InvalidArgument if a state is named "t".
std::vector<std::string> SampleColumns(const HybridModel& model);

// The samples of `result` (dense output plus both sides of every event) as a matrix with the
// columns of SampleColumns().
Eigen::MatrixXd SampleMatrix(const Samples& samples);

// Writes SampleColumns() / SampleMatrix() to `path` atomically (WriteCsvFile). Throws
// InvalidArgument if the samples are empty or not finite, hybridgait::Error if writing fails.
void WriteSamplesCsv(const std::string& path, const HybridModel& model, const Samples& samples);

}  // namespace hybridgait
