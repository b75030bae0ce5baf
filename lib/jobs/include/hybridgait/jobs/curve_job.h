// The curve job: a fold, period doubling or Neimark-Sacker point of a gait followed in two
// parameters (hybridgait/continuation/bifurcation_curve.h), as `hybridgait curve` and a study's
// `bifurcation_curve` job run it. Described, resolved once and run as the jobs of jobs.h are.
#pragma once

#include <optional>
#include <string>

#include "hybridgait/continuation/bifurcation_curve.h"
#include "hybridgait/core/name_table.h"
#include "hybridgait/jobs/model_inputs.h"
#include "hybridgait/text/json.h"

namespace hybridgait {

// The bifurcations a curve follows: BifurcationType's codimension-one points of a gait.
inline constexpr NamedValue<BifurcationType> kCurveTypeNames[] = {
    {BifurcationType::kFold, "fold"},
    {BifurcationType::kPeriodDoubling, "period_doubling"},
    {BifurcationType::kNeimarkSacker, "neimark_sacker"},
};
inline constexpr NameTable<BifurcationType> kCurveTypes{"curve type", kCurveTypeNames};

struct CurveJob {
  ModelInputOptions model;
  IntegratorFlags integrator;
  std::optional<BifurcationType> type;  // one of kCurveTypes (required)
  std::string param;  // continued (required)
  std::optional<double> to;  // where the curve ends in `param` (required)
  std::string with;   // the second parameter, free along the curve (required)
  std::string near;   // NAME2=VALUE: the bifurcation nearest VALUE starts the curve; empty: none
  std::optional<double> step;
  std::optional<double> max_step;
  std::optional<long> max_points;
  std::string out;   // CSV; empty: none
  std::string plot;  // SVG in the parameter plane; empty: none
  OptionPlaces places;
};

struct ResolvedCurveJob {
  ModelInputs in;
  BifurcationCurveOptions options;
  ContinuationOptions continuation;
  BifurcationCurveSearch search;
  std::string out, plot;
  std::string x_unit, y_unit;
};
ResolvedCurveJob ResolveCurveJob(const CurveJob& job, const ModelRegistry& models,
                                 bool check_paths = true);

struct CurveJobResult {
  ResolvedCurveJob job;
  BifurcationCurveResult curve;
};
CurveJobResult RunCurveJob(ResolvedCurveJob job);
// The curve reached `to`.
bool CurveJobSucceeded(const CurveJobResult& r);
// Writes the CSV and SVG the job names (only if the curve has points), all or nothing.
void WriteCurveJobFiles(const CurveJobResult& r);
Json CurveJobToJson(const CurveJobResult& r);

}  // namespace hybridgait
