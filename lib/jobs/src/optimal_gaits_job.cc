#include "hybridgait/jobs/optimal_gaits_job.h"

#include <cmath>

#include "hybridgait/core/errors.h"
#include "hybridgait/pictures/objective_plot.h"
#include "hybridgait/results/optimize_json.h"
#include "hybridgait/text/atomic_file.h"
#include "hybridgait/text/csv.h"

namespace hybridgait {

ResolvedOptimalGaitsJob ResolveOptimalGaitsJob(const OptimalGaitsJob& job,
                                               const ModelRegistry& models) {
  ResolvedOptimalGaitsJob r;
  r.optimize = ResolveOptimizeJob(job.optimize, models);
  r.along = job.along;
  const OptimalGaitsAlong& a = job.along.along;
  const HybridModel& m = *r.optimize.in.model;
  const OptimizeOptions& o = r.optimize.options;
  const std::string at = job.along.where.empty() ? std::string("along") : job.along.where;
  const auto fail = [&](const std::string& what) { throw PlacedInvalidArgument(at + ": " + what); };
  if (a.values.size() < 2) {
    fail("needs at least two values, got " + std::to_string(a.values.size()) +
         "; give n >= 2 (or a longer values list)");
  }
  if (a.param == kAlongMaxMultiplier) {
    if (job.optimize.max_multiplier) {
      fail("sweeps max_multiplier, which the job also sets to " +
           NumberForMessage(*job.optimize.max_multiplier) + "; remove max_multiplier");
    }
    for (const double v : a.values) {
      if (!option::kMaxMultiplier.Accepts(v)) {
        fail("the bound " + NumberForMessage(v) + " is invalid: " +
             option::kMaxMultiplier.RangeText() + "; give positive bounds");
      }
    }
    OptimizeOptions bounded = o;  // what every value's optimization will be asked
    bounded.max_multiplier = a.values.front();
    std::string why;
    if (!bounded.IsValid(&why)) fail("invalid with max_multiplier: " + why);
    return r;
  }
  if (!m.parameters().Find(a.param)) {
    std::vector<std::string> known;
    for (int i = 0; i < m.parameters().size(); ++i) known.push_back(m.parameters()[i].name);
    throw UnknownName(at + ".param: unknown parameter '" + a.param + "' of model " + m.name() +
                      "; known: " + JoinNames(known) + ", or " + kAlongMaxMultiplier);
  }
  for (const std::string& v : o.vary) {
    if (v == a.param) {
      fail("'" + a.param + "' is varied too (vary = [" + JoinNames(o.vary) +
           "]); sweep a parameter that is not varied");
    }
  }
  const Variable& p = m.parameters()[m.parameters().IndexOf(a.param)];
  for (const double v : a.values) {
    std::string why;
    if (!p.InBounds(v, &why)) {
      fail("the value " + NumberForMessage(v) + " of '" + a.param + "' is out of range: " + why +
           "; give values within it");
    }
  }
  return r;
}

OptimalGaitsJobResult RunOptimalGaitsJob(ResolvedOptimalGaitsJob job,
                                         const OptimalGaitsCallback& progress) {
  const ModelInputs& in = job.optimize.in;
  OptimalGaitsResult g = OptimalGaits(*in.model, in.y0, in.z0, in.p, job.optimize.options,
                                      job.along.along, progress);
  return {std::move(job), std::move(g)};
}

bool OptimalGaitsJobSucceeded(const OptimalGaitsJobResult& r) {
  return !r.gaits.points.empty() &&
         r.gaits.succeeded() == static_cast<int>(r.gaits.points.size());
}

namespace {

const char* StatusOf(const OptimalGaitsResult& g) {
  const int ok = g.succeeded();
  return ok == static_cast<int>(g.points.size()) ? "complete" : ok == 0 ? "failed" : "partial";
}

}  // namespace

Json OptimalGaitsJobToJson(const OptimalGaitsJobResult& r) {
  const HybridModel& m = *r.job.optimize.in.model;
  const OptimizeOptions& o = r.job.optimize.options;
  const OptimalGaitsResult& g = r.gaits;
  Json out;
  out["model"] = m.name();
  out["status"] = StatusOf(g);
  out["param"] = g.param;
  out["objective"] = o.objective;
  out["varied"] = o.vary;
  out["algorithm"] = ToString(o.algorithm);
  Json bounds = Json::object();
  if (!g.points.empty()) {
    for (const ParameterBounds& b : g.points.front().result.bounds) {
      bounds[b.name] = Json::array({JsonNumber(b.lower), JsonNumber(b.upper)});
    }
  }
  out["bounds"] = std::move(bounds);
  out["succeeded"] = g.succeeded();
  Json points = Json::array();
  for (const OptimalGaitPoint& q : g.points) {
    Json j = OptimizeToJson(m, q.result);
    j.erase("model");
    j["value"] = JsonNumber(q.value);
    j["warm_start"] = q.warm_start >= 0 ? Json(q.warm_start) : Json(nullptr);
    points.push_back(std::move(j));
  }
  out["points"] = std::move(points);
  out["message"] = std::to_string(g.succeeded()) + " of " + std::to_string(g.points.size()) +
                   " values of " + g.param + " optimized";
  return out;
}

std::string OptimalGaitsJobCsv(const OptimalGaitsJobResult& r) {
  const OptimizeOptions& o = r.job.optimize.options;
  const OptimalGaitsResult& g = r.gaits;
  std::vector<std::string> columns{g.param, o.objective};
  for (const std::string& v : o.vary) columns.push_back(v);
  for (const char* c : {"final_max_abs_multiplier", "final_stability_measure", "status",
                        "evaluations"}) {
    columns.emplace_back(c);
  }
  std::vector<std::vector<std::string>> rows;
  for (const OptimalGaitPoint& q : g.points) {
    const OptimizeResult& x = q.result;
    std::vector<std::string> row{FormatCsvCell(q.value), FormatCsvCell(x.final_objective)};
    for (size_t i = 0; i < o.vary.size(); ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      row.push_back(k < x.final_values.size() ? FormatCsvCell(x.final_values[k]) : "");
    }
    row.push_back(FormatCsvCell(x.final_max_abs_multiplier));
    row.push_back(FormatCsvCell(x.final_stability_measure));
    row.emplace_back(ToString(x.status));
    row.push_back(std::to_string(x.evaluations));
    rows.push_back(std::move(row));
  }
  return FormatCsvCells(columns, rows);
}

std::string OptimalGaitsJobPlot(const OptimalGaitsJobResult& r) {
  const OptimalGaitsResult& g = r.gaits;
  const std::string& objective = r.job.optimize.options.objective;
  const bool bound = g.param == kAlongMaxMultiplier;
  ObjectiveSeries along{bound ? "against the bound" : "optimal " + objective, {}, {},
                        plot::Line::kStable};
  ObjectiveSeries achieved{"against the achieved max |mu|", {}, {}, plot::Line::kUnstable};
  bool any = false;
  for (const OptimalGaitPoint& q : g.points) {
    const double y = q.succeeded ? q.result.final_objective : std::nan("");
    any = any || std::isfinite(y);
    along.x.push_back(q.value);
    along.y.push_back(y);
    achieved.x.push_back(q.result.final_max_abs_multiplier);
    achieved.y.push_back(y);
  }
  if (!any) return "";
  std::vector<ObjectiveSeries> series{along};
  if (bound) series.push_back(achieved);
  return ObjectiveAlongSvg(series, bound ? "max |multiplier| (bound, achieved)" : g.param,
                           "optimal " + objective,
                           "Optimal " + objective + " along " + g.param);
}

void WriteOptimalGaitsJobFiles(const OptimalGaitsJobResult& r) {
  std::vector<OutputFile> files;
  if (!r.job.out.empty()) files.push_back({r.job.out, OptimalGaitsJobCsv(r)});
  const std::string svg = r.job.plot.empty() ? std::string() : OptimalGaitsJobPlot(r);
  if (!svg.empty()) files.push_back({r.job.plot, svg});
  WriteFilesAtomically(files);
}

}  // namespace hybridgait
