// The optimal_gaits job (a study job kind): an optimize job's description and `along`, the
// parameter (or the bound max_multiplier) whose values it re-optimizes at, in order, each
// warm-started from the last success's optimum (hybridgait/optimize/optimal_gaits.h). Described,
// resolved, run and written as the job layer's other jobs (hybridgait/jobs/jobs.h).
//
// Its document (NAME.json): {"status": "complete" (every value optimized) | "partial" | "failed"
// (none), "message", "model", "param", "objective", "varied", "algorithm", "bounds", "succeeded",
// "points": [one optimize document per value (the optimize JSON without "model"), with "value"
// and "warm_start" (the index of the point it started from; null: the job's start)]}. Its CSV
// (NAME.csv): one row per value: the parameter, the final objective, the optimized parameters,
// final_max_abs_multiplier, final_stability_measure, status, evaluations (an empty cell where a
// failed value has no number). Its plot (NAME.svg): the final objective against the parameter;
// along max_multiplier also against the achieved largest multiplier modulus.
#pragma once

#include <string>
#include <vector>

#include "hybridgait/jobs/field_kinds.h"
#include "hybridgait/jobs/jobs.h"
#include "hybridgait/optimize/optimal_gaits.h"

namespace hybridgait {

// The values to optimize at, as a study file gives them: along = {param = NAME, from = X, to = Y,
// n = N} or {param = NAME, values = [...]}; param = "max_multiplier" sweeps the bound.
struct AlongSpec {
  OptimalGaitsAlong along;
  std::string where;  // "FILE:LINE: jobs[K].along", for messages
};

// v(const AlongField&, AlongSpec&): a study key only.
struct AlongField {
  FieldInfo info;
};

struct OptimalGaitsJob {
  OptimizeJob optimize;
  AlongSpec along;
};

namespace field {
inline constexpr const char* kOptimalGaitsNeedsAlong =
    "an optimal_gaits job needs along; add e.g. along = {param = \"slope\", from = 0.004, to = "
    "0.008, n = 5} (or param = \"max_multiplier\", values = [0.72, 0.68])";
}  // namespace field

// Its fields (hybridgait/jobs/job_fields.h): the optimize job's, then along.
template <typename J, typename V>
auto VisitFields(J& job, V&& v) -> field::IfJob<J, OptimalGaitsJob> {
  VisitFields(job.optimize, v);
  FieldInfo along = field::Info(
      "along",
      "Values to optimize at, in order, each from the previous optimum: {param = NAME, from = X, "
      "to = Y, n = N} or {param = NAME, values = [...]}; param = \"max_multiplier\" sweeps the "
      "bound on the multipliers' modulus",
      "", "TABLE", "{param = \"slope\", from = 0.004, to = 0.008, n = 5}", kStudyField);
  along.required = field::kOptimalGaitsNeedsAlong;
  v(AlongField{std::move(along)}, job.along);
}

struct ResolvedOptimalGaitsJob {
  ResolvedOptimizeJob optimize;
  AlongSpec along;
  std::string out, plot;  // CSV and SVG paths; empty: none
};
// Resolves the optimize part as ResolveOptimizeJob does, then checks `along` against the model
// and the options (OptimalGaits' checks), naming along's place. Throws InvalidArgument /
// UnknownName.
ResolvedOptimalGaitsJob ResolveOptimalGaitsJob(const OptimalGaitsJob& job,
                                               const ModelRegistry& models);

struct OptimalGaitsJobResult {
  ResolvedOptimalGaitsJob job;
  OptimalGaitsResult gaits;
};
OptimalGaitsJobResult RunOptimalGaitsJob(ResolvedOptimalGaitsJob job,
                                         const OptimalGaitsCallback& progress = {});
// Every value optimized.
bool OptimalGaitsJobSucceeded(const OptimalGaitsJobResult& r);
Json OptimalGaitsJobToJson(const OptimalGaitsJobResult& r);
std::string OptimalGaitsJobCsv(const OptimalGaitsJobResult& r);
// The plot; empty if no value has a finite objective.
std::string OptimalGaitsJobPlot(const OptimalGaitsJobResult& r);
// Writes the CSV and the SVG the job names (the SVG only if there is a plot), all or nothing.
void WriteOptimalGaitsJobFiles(const OptimalGaitsJobResult& r);

}  // namespace hybridgait
