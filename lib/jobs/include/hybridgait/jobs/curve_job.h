// The curve job: a fold, period doubling or Neimark-Sacker point of a gait followed in two
// parameters (hybridgait/continuation/bifurcation_curve.h), as `hybridgait curve` and a study's
// `bifurcation_curve` job run it. Described, resolved once and run as the jobs of jobs.h are.
#pragma once

#include <optional>
#include <string>

#include "hybridgait/continuation/bifurcation_curve.h"
#include "hybridgait/core/name_table.h"
#include "hybridgait/jobs/branch_fields.h"
#include "hybridgait/jobs/field_kinds.h"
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

// Where on the branch in the second parameter the curve starts: the bifurcation nearest `value`
// of parameter `name` (--near NAME2=VALUE; NAME2 must be the job's `with`, which a study's
// `near = VALUE` and Python's near=VALUE imply).
struct CurveNear {
  std::string name;
  double value = 0;
};

struct CurveJob {
  ModelInputOptions model;
  IntegratorFlags integrator;
  std::optional<BifurcationType> type;  // one of kCurveTypes (required)
  std::string param;  // continued (required)
  std::optional<double> to;  // where the curve ends in `param` (required)
  std::string with;   // the second parameter, free along the curve (required)
  std::optional<CurveNear> near;  // unset: the bifurcation nearest `with`'s start value
  std::optional<double> step;
  std::optional<double> max_step;
  std::optional<long> max_points;
  std::string out;   // CSV; empty: none
  std::string plot;  // SVG in the parameter plane; empty: none
  OptionPlaces places;
};

// Its fields (hybridgait/jobs/job_fields.h).
template <typename J, typename V>
auto VisitFields(J& job, V&& v) -> field::IfJob<J, CurveJob> {
  v(GroupField{"model"}, job.model);
  v(ChoiceField<BifurcationType>{
        field::Required(field::Info("type", "fold, period_doubling or neimark_sacker", "",
                                    "TYPE", "period_doubling"),
                        "a bifurcation_curve job needs type; add e.g. type = "
                        "\"period_doubling\""),
        kCurveTypes},
    job.type);
  field::BranchTexts texts;
  texts.param_help = "The parameter the curve is followed in (e.g. mh)";
  texts.param_example = "mh";
  texts.param_required = "a bifurcation_curve job needs param; add e.g. param = \"mh\"";
  texts.to_required = "a bifurcation_curve job needs to; add e.g. to = 11.0";
  texts.step_default = "0.01";
  texts.max_step_default = "0.1";
  texts.max_points_default = "200";
  field::VisitBranchFields(
      v, texts, job.param, job.to, job.step, job.max_step, job.max_points, job.places, [&] {
        v(TextField{field::Required(
              field::Info("with",
                          "The second parameter, free along the curve; the bifurcation is first "
                          "located on the branch in it (e.g. slope)",
                          "", "NAME2", "slope"),
              "a bifurcation_curve job needs with; add e.g. with = \"slope\"")},
          job.with);
        v(NearField{field::Info("near",
                                "Start from the bifurcation on the branch in NAME2 nearest VALUE "
                                "(default: nearest NAME2's start value)",
                                "", "NAME2=VALUE", "0.0766")},
          job.near, job.with);
      });
  v(GroupField{"integrator"}, job.integrator);
  v(TextField{field::Info("out", "Write the curve as CSV, one row per point", "", "FILE.csv",
                          "curve.csv", kCliAndPython)},
    job.out);
  v(TextField{field::Info("plot", "Write an SVG of the curve in the parameter plane", "",
                          "FILE.svg", "curve.svg", kCliAndPython)},
    job.plot);
}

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
// The curve's picture (SVG) the job's plot path gets; empty if it names none or the curve has no
// points.
std::string CurveJobPlot(const CurveJobResult& r);
// Writes the CSV and SVG the job names (only if the curve has points), all or nothing.
void WriteCurveJobFiles(const CurveJobResult& r);
Json CurveJobToJson(const CurveJobResult& r);

}  // namespace hybridgait
